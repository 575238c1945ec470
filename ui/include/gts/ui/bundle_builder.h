#pragma once
// Builds ViewBundles off the GUI thread: loads the view through the dataset's cache, its
// instances' meshes, renders their visibility with one shared Embree renderer (meshes are added
// once per dataset), and matches the loaded hypotheses against the view's labels.
#include <deque>
#include <future>
#include <map>
#include <memory>
#include <mutex>
#include <tuple>

#include "gts/dataset/dataset.h"
#include "gts/dataset/hypothesis.h"
#include "gts/eval/matching.h"
#include "gts/render/renderer.h"
#include "gts/ui/view_bundle.h"

namespace gts::ui {

class BundleBuilder {
 public:
  explicit BundleBuilder(std::shared_ptr<const Dataset> dataset);
  const std::shared_ptr<const Dataset>& dataset() const { return dataset_; }

  // What the hypotheses are matched with; a null set means no hypotheses are loaded.
  struct HypothesisInput {
    std::shared_ptr<const HypothesisSet> hypotheses;
    // Names the view's hypotheses: bundles of equal versions are interchangeable (the cache key).
    long hypothesesVersion = 0;
    // The built-in detector's explanation of the view (null: imported results or none): its
    // clusters, candidates and table plane travel with the bundle.
    std::shared_ptr<const detect::ViewDetections> detections;
    bool showRejected = true;  // false: hypotheses the detector did not declare are left out
    MatchOptions match;
    LabelSet labels = LabelSet::Original;
    // The corrected ground truth of the view (from the annotation document), replacing the
    // dataset's own when set; `edited` flags them. `revision` names the document state so that
    // cached bundles of older states are not reused.
    std::optional<std::vector<GtInstance>> instances;
    std::vector<bool> edited;
    long revision = 0;
  };

  // Thread-safe. Throws gts::Error when the view cannot be loaded; a mesh that cannot be loaded
  // leaves that instance without a mesh (and notes it in `warnings`).
  // `cacheUse` Peek leaves the dataset's cache of views as it was (a survey of every view).
  std::shared_ptr<ViewBundle> build(int sceneIndex, int viewIndex, const HypothesisInput& input,
                                    std::vector<std::string>* warnings = nullptr,
                                    Dataset::CacheUse cacheUse = Dataset::CacheUse::Keep);

  // The cached bundle when it is built already (a view built ahead), else null; never waits.
  std::shared_ptr<const ViewBundle> ready(int sceneIndex, int viewIndex,
                                          const HypothesisInput& input);

  // build() through a small cache of recent bundles; a request for a bundle that another thread
  // is building (a prefetch of the next view, say) waits for that build instead of repeating it.
  std::shared_ptr<const ViewBundle> cached(int sceneIndex, int viewIndex,
                                           const HypothesisInput& input);

 private:
  // The renderer handle of an object's mesh, adding it on first use; -1 when it has none.
  int meshHandle(int objectId, std::shared_ptr<const Mesh>* mesh,
                 std::vector<std::string>* warnings);
  // ViewBundle::solutionDepth of a verified view; empty otherwise.
  cv::Mat solutionDepth(const View& view, const detect::ViewDetections& d,
                        std::vector<std::string>* warnings);

  std::shared_ptr<const Dataset> dataset_;
  Renderer renderer_;
  std::mutex mutex_;  // guards renderer_.addMesh and handles_
  std::map<int, std::pair<int, std::shared_ptr<const Mesh>>> handles_;

  using CacheKey = std::tuple<int, int, long, bool, double, int, long>;
  static CacheKey keyOf(int sceneIndex, int viewIndex, const HypothesisInput& input);
  std::mutex cacheMutex_;
  std::map<CacheKey, std::shared_future<std::shared_ptr<const ViewBundle>>> cache_;
  std::deque<CacheKey> cacheOrder_;  // oldest first
  static constexpr std::size_t kCacheSize = 6;
};

}  // namespace gts::ui
