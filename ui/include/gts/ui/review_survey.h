#pragma once
// The review survey: measures, in the background, the views the user has not opened, so that the
// Dataset dock's Review column counts every view's instances flagged by the measurement, not only
// its labels still unknown (a view whose instances the measurement flags would look done).
//
// It uses spare time only: one view per job, started after the window has had no other job for
// a second, on the job manager's idle lane (one thread, at a lower CPU priority, its loops kept on
// that thread); a view load, an export or a detection started meanwhile finds at most one view
// being measured. Views read for it do not enter the dataset's cache of views. A view is measured
// again only when its ground truth changed since (an edit of several views re-measures those).
#include <QObject>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <utility>

#include "gts/ui/bundle_builder.h"

class QTimer;

namespace gts::ui {

class JobManager;
struct ViewBundle;

// What the Review column says of a built view: instances needing review (flagged by the
// measurement or still unknown) and, of those, manual labels the measurement contradicts.
struct ReviewCount {
  int review = 0;
  int contradicted = 0;
};
ReviewCount reviewCountOf(const ViewBundle& bundle);

class ReviewSurvey : public QObject {
  Q_OBJECT
 public:
  // What a view would be built from now (the corrected ground truth), read on the GUI thread.
  using InputFor = std::function<BundleBuilder::HypothesisInput(int scene, int view)>;
  ReviewSurvey(JobManager& jobs, InputFor inputFor, QObject* parent);

  // A newly opened dataset: nothing is measured yet; the survey starts once the window is idle.
  void reset(std::shared_ptr<BundleBuilder> builder);
  // The view shown: its own bundle counts it (measured as it is now), the survey skips it.
  void setShown(int scene, int view);
  // The ground truth may have changed: queues the views whose ground truth differs from what
  // they were measured with.
  void refresh();
  // Views queued and not measured yet.
  int remaining() const { return int(todo_.size()); }
  // How long the window must be free of other jobs before a view is measured.
  static constexpr int kIdleMs = 1000;

 Q_SIGNALS:
  // A view's count, measured.
  void measured(int scene, int view, int review, int contradicted);
  // Every queued view has been measured (`views` of them since the queue was last empty).
  void finished(int views);

 private:
  void onJobsChanged();
  void measureNext();

  JobManager& jobs_;
  InputFor inputFor_;
  std::shared_ptr<BundleBuilder> builder_;
  QTimer* idle_;
  std::deque<std::pair<int, int>> todo_;
  // The ground-truth fingerprint each view was last measured (or shown) with.
  std::map<std::pair<int, int>, std::size_t> measuredWith_;
  std::pair<int, int> shown_{-1, -1};
  bool measuring_ = false;
  int measuredSinceEmpty_ = 0;
  long generation_ = 0;  // bumped by reset(): a step of an older dataset is dropped
};

}  // namespace gts::ui
