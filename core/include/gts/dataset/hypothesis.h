#pragma once
// A detection hypothesis (an object and its pose in one view, with the detector's score) and the
// set of hypotheses of a run, grouped per view. Both an imported results file (BOP CSV) and the
// built-in detector produce these; the GUI overlays them and the evaluation matches them to the
// ground truth.
#include <Eigen/Geometry>
#include <cstddef>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace gts {

enum class HypothesisSource { Imported, BuiltIn };

const char* toString(HypothesisSource s);  // "imported", "built_in"
// Parses the names toString() gives; throws gts::Error on anything else.
HypothesisSource hypothesisSourceFromString(const std::string& s);

struct Hypothesis {
  int sceneId = 0;  // SceneInfo::id (BOP scene_id)
  int viewId = 0;   // ViewInfo::id (BOP im_id)
  int objectId = 0;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  // model -> camera, metres
  double score = 0.0;  // higher = more confident; comparable within one run only
  // Whether the detector declares it a detection (its score passed the detector's threshold).
  // Only declared hypotheses are evaluated; the others are kept so the GUI can show why they
  // were rejected.
  bool declared = true;
  std::optional<double> time;  // seconds the detector spent on the view, when known
  HypothesisSource source = HypothesisSource::Imported;
  std::string origin;  // the results file it was read from, or the detector's name
  // Filled by the built-in detector, shown by the GUI; empty for imported results.
  std::map<std::string, double> modalityScores;  // e.g. "sift", "shape", "color"
  std::map<std::string, double> metafeatures;
};

// The hypotheses of a run, per (sceneId, viewId). A view present with no hypotheses means "the
// detector ran on it and found nothing", which differs from a view it never ran on.
class HypothesisSet {
 public:
  using ViewKey = std::pair<int, int>;  // (sceneId, viewId)

  // Appends h to the hypotheses of its view (h.sceneId, h.viewId).
  void add(Hypothesis h);
  // Replaces the hypotheses of one view (an empty vector records "ran, found nothing"). Their
  // sceneId and viewId are set to the view's, so they cannot disagree with their key.
  void setView(int sceneId, int viewId, std::vector<Hypothesis> hypotheses);
  void eraseView(int sceneId, int viewId);
  void clear();

  // The view's hypotheses in insertion order (the order match indices refer to); an empty
  // vector when the view has none or is absent.
  const std::vector<Hypothesis>& forView(int sceneId, int viewId) const;
  bool hasView(int sceneId, int viewId) const;
  std::vector<ViewKey> viewKeys() const;  // ascending
  const std::map<ViewKey, std::vector<Hypothesis>>& byView() const { return views_; }

  std::size_t size() const { return count_; }  // hypotheses over all views
  std::size_t viewCount() const { return views_.size(); }
  bool empty() const { return count_ == 0; }

  // Re-declares every hypothesis by a new threshold: declared = score >= minScore.
  void declareByThreshold(double minScore);

 private:
  std::map<ViewKey, std::vector<Hypothesis>> views_;
  std::size_t count_ = 0;
};

}  // namespace gts
