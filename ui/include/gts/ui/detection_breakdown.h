#pragma once
// The lower half of the Hypotheses dock: why the detector decided as it did for the cluster of
// the selected hypothesis. The cluster's size and features, the decision (declared, or the rule
// that rejected it, in words, with the ratio to the runner-up and the colour check), and every
// candidate object ranked by RANSAC score with its SIFT / colour / shape verification scores,
// its inliers and, unfolded, its metafeatures (Table II). Selecting a candidate asks the views to
// show its pose and inliers. Imported results have no breakdown: it says so.
#include <QWidget>
#include <memory>

class QLabel;
class QTreeWidget;

namespace gts {
class Dataset;
}

namespace gts::ui {

struct CandidateOverlay;
struct ViewBundle;

// What the views draw for candidate `candidate` of cluster `cluster` of the bundle's detections
// (its mesh from `dataset`, its pose, its inliers); null when there is no such candidate.
std::shared_ptr<const CandidateOverlay> candidateOverlay(const ViewBundle& bundle,
                                                         const Dataset& dataset, int cluster,
                                                         int candidate);

class DetectionBreakdown : public QWidget {
  Q_OBJECT
 public:
  explicit DetectionBreakdown(QWidget* parent = nullptr);
  // Shows the cluster of `bundle`'s hypothesis `hypothesis` (-1: none selected).
  void show(std::shared_ptr<const ViewBundle> bundle, int hypothesis);
  int cluster() const { return cluster_; }  // -1: none shown
  // -1: none; otherwise an index into the cluster's candidates (RANSAC order).
  int selectedCandidate() const;
  void selectCandidate(int candidate);  // emits candidateSelected
  QTreeWidget* tree() const { return tree_; }
  QLabel* summary() const { return summary_; }

 Q_SIGNALS:
  void candidateSelected(int cluster, int candidate);

 private:
  QLabel* summary_ = nullptr;
  QTreeWidget* tree_ = nullptr;
  std::shared_ptr<const ViewBundle> bundle_;
  int cluster_ = -1;
};

}  // namespace gts::ui
