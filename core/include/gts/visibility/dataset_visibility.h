#pragma once
// Visibility of every ground-truth instance of a whole dataset: computeVisibility per view on the
// core's parallel loop, sharing one Renderer (each mesh added once), the sensitivity to delta, the
// auto label under a LabelPolicy and the "needs review" flag. The dataset itself is not changed:
// applyAutoLabels() turns a view's results into labels when a caller wants them.
#include <cstddef>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "gts/common/progress.h"
#include "gts/dataset/dataset.h"
#include "gts/visibility/label_policy.h"
#include "gts/visibility/review.h"
#include "gts/visibility/sensitivity.h"
#include "gts/visibility/visibility.h"

namespace gts {

struct DatasetVisibilityOptions {
  double delta = 0.015;  // metres: the main delta, for the stats and the auto label
  // The fraction that drives the auto label. Occluder-aware by default: measured against the
  // generator's exact fractions on the default synthetic dataset (2580 instances) it has a mean
  // absolute error of 0.0013 against BOP's 0.021, classifies 99.7 % of fully occluded instances
  // right (BOP 95.2 %: pixels without depth, as along every occluder's edges, count visible, and
  // so do hidden parts less than delta behind their occluder) and 99.8 % of Willow-20
  // membership (BOP 97.7 %). BOP's rule misses all three targets there; `--rule bop` keeps it.
  VisibilityRule rule = VisibilityRule::OccluderAware;
  std::vector<double> sensitivityDeltas = defaultSensitivityDeltas();
  int fillRadius = 16;       // VisibilityOptions::fillRadius
  double grazingDeg = 75.0;  // VisibilityOptions::grazingDeg
  LabelPolicy policy;
  int threads = 0;  // views computed at once; 0 = hardware threads
  // The ids of the scenes to compute (a shard's, gts/dataset/shard.h, which may hold none);
  // unset: every scene.
  std::optional<std::vector<int>> onlyScenes;
};

struct InstanceResult {
  int objectId = 0, instanceIndex = 0;
  bool computed = false;  // false when the object has no mesh (then only the source is set)
  // What the dataset says.
  std::optional<double> sourceFraction;
  VisibilityLabel sourceLabel = VisibilityLabel::Unknown;
  Provenance sourceProvenance = Provenance::Source;
  // What was computed.
  VisibilityStats bop;
  double occluderAwareFraction = 0;
  int pxVisible = 0, pxOccludedByLabelled = 0, pxOccludedByUnlabelled = 0, pxNoDepth = 0,
      pxNoDepthOccluded = 0, pxNoDepthGrazing = 0, pxNoDepthShadow = 0, pxNoDepthUncertain = 0;
  double fraction = 0;                  // the rule's fraction at the main delta
  std::vector<double> fractionAtDelta;  // the rule's fraction at each sensitivity delta
  std::vector<double> bopFractionAtDelta, occluderAwareFractionAtDelta;
  VisibilityLabel autoLabel = VisibilityLabel::Unknown;
  bool needsReview = false;
  std::string reviewReason;
};

struct ViewResult {
  std::size_t sceneIndex = 0, viewIndex = 0;
  int sceneId = 0, viewId = 0;
  std::vector<InstanceResult> instances;  // in the order of the view's instances
  double loadSeconds = 0, computeSeconds = 0;
};

struct DatasetVisibility {
  DatasetVisibilityOptions options;
  std::vector<ViewResult> views;  // in dataset order (scene by scene)
  int threads = 1;
  double seconds = 0;              // wall time of the whole run
  std::vector<std::string> notes;  // e.g. objects without a mesh, whose instances were skipped

  int instanceCount() const;  // computed instances
  int needsReviewCount() const;
  // Instances not computed because their object has no usable mesh (the notes name the files).
  int skippedInstanceCount() const;
};

// Runs over every view. Reports progress per view and checks for cancel between views (throws
// gts::Cancelled). Throws gts::Error naming the file when a view cannot be loaded.
DatasetVisibility computeDatasetVisibility(const Dataset& dataset,
                                           const DatasetVisibilityOptions& options,
                                           ProgressSink& progress);

// The renderer handles of `dataset`'s meshes by object id, each mesh added once. A model without
// a usable mesh gets no handle and a note in `notes` (its instances are then skipped).
std::map<int, int> addDatasetMeshes(const Dataset& dataset, Renderer& renderer,
                                    std::vector<std::string>& notes);

// The visibility of `instances` seen in `view` (its depth and intrinsics; the view's own
// instances are not used), for instances that differ from the dataset's, such as an annotation
// document's corrected ones; computeDatasetVisibility runs it on each view's own. Instances
// whose object has no handle in `meshHandles` are not computed and do not occlude, as in the
// GUI. The result's scene and view indices are left 0. When `visibility` is given it receives
// one InstanceVisibility per instance, with masks (empty for the ones not computed).
ViewResult computeInstancesVisibility(const View& view, const std::vector<GtInstance>& instances,
                                      const Renderer& renderer,
                                      const std::map<int, int>& meshHandles,
                                      const DatasetVisibilityOptions& options,
                                      int renderThreads = 0,
                                      std::vector<InstanceVisibility>* visibility = nullptr);

// The per-instance result of one view's visibility (exposed so the GUI and tests can derive
// the same result from one computeVisibility call).
InstanceResult makeInstanceResult(const GtInstance& source, const InstanceVisibility& v,
                                  const DatasetVisibilityOptions& options);

// Sets the auto label and fraction of each computed instance (matched by position) under the
// policy; Manual labels stay. Returns how many instances changed.
int applyAutoLabels(std::vector<GtInstance>& instances, const ViewResult& result,
                    const LabelPolicy& policy);

}  // namespace gts
