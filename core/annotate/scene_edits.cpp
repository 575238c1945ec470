#include "gts/annotate/scene_edits.h"

#include <algorithm>
#include <map>

#include "gts/annotate/document.h"
#include "gts/common/error.h"

namespace gts {

namespace {

const SceneInfo& sceneOf(const AnnotationDocument& doc, int sceneId, int viewId) {
  const auto idx = doc.indexOf(sceneId, viewId);
  if (!idx)
    throw Error("scene " + std::to_string(sceneId) + " view " + std::to_string(viewId) +
                " is not in the dataset");
  return doc.dataset().scenes()[idx->first];
}

// Whether the view already has an instance of the object where `pose` puts it (within 3 cm):
// the object was missing in one view only, and the others keep theirs.
bool alreadyThere(const AnnotationDocument& doc, int sceneId, int viewId, int objectId,
                  const Eigen::Isometry3d& pose) {
  const auto idx = doc.indexOf(sceneId, viewId);
  if (!idx) return false;
  for (const GtInstance& g : doc.instances(idx->first, idx->second))
    if (g.objectId == objectId && (g.pose.translation() - pose.translation()).norm() < 0.03)
      return true;
  return false;
}

// The other views of the scene that see `pose` (model -> camera of viewId) and lack the object
// there, with their pose of it; none unless viewId itself has a camera pose.
std::vector<std::pair<int, Eigen::Isometry3d>> otherViews(const AnnotationDocument& doc,
                                                          const SceneInfo& scene, int viewId,
                                                          int objectId,
                                                          const Eigen::Isometry3d& pose) {
  std::vector<std::pair<int, Eigen::Isometry3d>> out;
  const auto own = std::find_if(scene.views.begin(), scene.views.end(),
                                [&](const ViewInfo& v) { return v.id == viewId; });
  if (own == scene.views.end() || !own->cameraToScene) return out;
  const Eigen::Isometry3d sceneFromModel = *own->cameraToScene * pose;
  for (const ViewInfo& v : scene.views) {
    if (v.id == viewId || !v.cameraToScene) continue;
    const Eigen::Isometry3d there = v.cameraToScene->inverse() * sceneFromModel;
    if (!alreadyThere(doc, scene.id, v.id, objectId, there)) out.emplace_back(v.id, there);
  }
  return out;
}

// An index for `objectId` free in every listed view (and in `taken`, indices this batch has
// already handed out for the object).
int freeIndex(const AnnotationDocument& doc, int sceneId, const std::vector<int>& views,
              int objectId, const std::map<int, int>& taken) {
  int index = 0;
  for (int v : views)
    index = std::max(index, doc.nextInstanceIndex(sceneId, v, objectId));
  if (const auto it = taken.find(objectId); it != taken.end()) index = std::max(index, it->second);
  return index;
}

// The instance as the other views get it: where the user has not looked.
GtInstance unseen(GtInstance g, const Eigen::Isometry3d& pose) {
  g.pose = pose;
  g.label = VisibilityLabel::Unknown;
  g.provenance = Provenance::Auto;
  g.visibleFraction.reset();
  return g;
}

}  // namespace

std::unique_ptr<BatchCommand> makeAddToSceneCommand(const AnnotationDocument& doc, int sceneId,
                                                    int viewId, GtInstance instance,
                                                    std::string reason) {
  const SceneInfo& scene = sceneOf(doc, sceneId, viewId);
  const auto others = otherViews(doc, scene, viewId, instance.objectId, instance.pose);
  std::vector<int> views{viewId};
  for (const auto& [v, pose] : others)
    views.push_back(v);
  const int index = freeIndex(doc, sceneId, views, instance.objectId, {});
  auto batch =
      std::make_unique<BatchCommand>("Add object " + std::to_string(instance.objectId), reason);
  for (const auto& [v, pose] : others)
    batch->add(
        std::make_unique<AddInstanceCommand>(sceneId, v, unseen(instance, pose), reason, index));
  batch->add(
      std::make_unique<AddInstanceCommand>(sceneId, viewId, std::move(instance), reason, index));
  return batch;
}

std::unique_ptr<BatchCommand> makeRemoveFromSceneCommand(const AnnotationDocument& doc,
                                                         const InstanceKey& key,
                                                         std::string reason) {
  const std::optional<GtInstance> g = doc.instance(key);
  if (!g) throw Error("cannot remove " + toString(key) + ": there is no such instance");
  auto batch = std::make_unique<BatchCommand>(
      "Remove object " + std::to_string(key.objectId) + " #" + std::to_string(key.instanceIndex),
      reason);
  for (const auto& [other, pose] : doc.sameInstanceInOtherViews(key, g->pose))
    batch->add(std::make_unique<RemoveInstanceCommand>(other, reason));
  batch->add(std::make_unique<RemoveInstanceCommand>(key, reason));
  return batch;
}

std::unique_ptr<BatchCommand> makePromoteToSceneCommand(
    const AnnotationDocument& doc, const std::vector<std::pair<Hypothesis, int>>& hypotheses,
    std::string reason) {
  auto batch = std::make_unique<BatchCommand>(
      hypotheses.size() == 1 ? "Promote a detection" : "Promote the view's detections", reason);
  std::map<int, int> taken;  // object -> the next index this batch may use
  for (const auto& [h, i] : hypotheses) {
    if (doc.isPromoted(hypothesisKey(h, i))) continue;
    const SceneInfo& scene = sceneOf(doc, h.sceneId, h.viewId);
    const auto others = otherViews(doc, scene, h.viewId, h.objectId, h.pose);
    std::vector<int> views{h.viewId};
    for (const auto& [v, pose] : others)
      views.push_back(v);
    const int index = freeIndex(doc, h.sceneId, views, h.objectId, taken);
    taken[h.objectId] = index + 1;
    GtInstance g;
    g.objectId = h.objectId;
    for (const auto& [v, pose] : others)
      batch->add(
          std::make_unique<AddInstanceCommand>(h.sceneId, v, unseen(g, pose), reason, index));
    batch->add(std::make_unique<PromoteHypothesisCommand>(h, i, reason, index));
  }
  return batch;
}

}  // namespace gts
