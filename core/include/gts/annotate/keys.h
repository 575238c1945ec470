#pragma once
// Stable identities of what a user edits: a ground-truth instance of one view, and a detection
// hypothesis of one view. Both use dataset ids (SceneInfo::id, ViewInfo::id), not indices, so a
// project's corrections still refer to the same things when the dataset's views are listed in a
// different order.
#include <string>
#include <tuple>

namespace gts {

struct Hypothesis;

// A source instance keeps its (objectId, instanceIndex) from the dataset; every reader makes
// that pair unique within a view (TUW: the K in the file name, BOP: the k-th entry of that object
// in scene_gt.json). An added instance gets the next free instance index of its object in the
// view, so it never collides with a source instance.
struct InstanceKey {
  int sceneId = 0, viewId = 0, objectId = 0, instanceIndex = 0;

  auto tie() const { return std::tie(sceneId, viewId, objectId, instanceIndex); }
  bool operator<(const InstanceKey& o) const { return tie() < o.tie(); }
  bool operator==(const InstanceKey& o) const { return tie() == o.tie(); }
  bool operator!=(const InstanceKey& o) const { return !(*this == o); }
};

// A hypothesis is identified by its position in HypothesisSet::forView (the order of its results
// file, which reloading keeps) together with its object and score, so that a results file that
// changed on disk does not silently attach an old rejection to a different detection.
struct HypothesisKey {
  int sceneId = 0, viewId = 0;
  int index = 0;  // position in HypothesisSet::forView(sceneId, viewId)
  int objectId = 0;
  double score = 0.0;

  auto tie() const { return std::tie(sceneId, viewId, index, objectId, score); }
  bool operator<(const HypothesisKey& o) const { return tie() < o.tie(); }
  bool operator==(const HypothesisKey& o) const { return tie() == o.tie(); }
  bool operator!=(const HypothesisKey& o) const { return !(*this == o); }
};

// The key of forView(h.sceneId, h.viewId)[index].
HypothesisKey hypothesisKey(const Hypothesis& h, int index);

// For messages and the change log: "scene 1 view 4 object 7 #0", "scene 1 view 4 hypothesis 2".
std::string toString(const InstanceKey& key);
std::string toString(const HypothesisKey& key);

}  // namespace gts
