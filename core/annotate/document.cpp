#include "gts/annotate/document.h"

#include <algorithm>
#include <limits>

#include "gts/annotate/project.h"
#include "gts/common/error.h"
#include "gts/dataset/hypothesis.h"

namespace gts {

HypothesisKey hypothesisKey(const Hypothesis& h, int index) {
  return HypothesisKey{h.sceneId, h.viewId, index, h.objectId, h.score};
}

std::string toString(const InstanceKey& k) {
  return "scene " + std::to_string(k.sceneId) + " view " + std::to_string(k.viewId) + " object " +
         std::to_string(k.objectId) + " #" + std::to_string(k.instanceIndex);
}

std::string toString(const HypothesisKey& k) {
  return "scene " + std::to_string(k.sceneId) + " view " + std::to_string(k.viewId) +
         " hypothesis " + std::to_string(k.index) + " (object " + std::to_string(k.objectId) + ")";
}

AnnotationDocument::AnnotationDocument(std::shared_ptr<const Dataset> dataset,
                                       Corrections corrections)
    : dataset_(std::move(dataset)), corrections_(std::move(corrections)) {
  if (!dataset_) throw Error("an annotation document needs a dataset");
  const auto& scenes = dataset_->scenes();
  for (std::size_t s = 0; s < scenes.size(); ++s)
    for (std::size_t v = 0; v < scenes[s].views.size(); ++v)
      indexOfIds_.emplace(std::make_pair(scenes[s].id, scenes[s].views[v].id),
                          std::make_pair(s, v));
}

AnnotationDocument AnnotationDocument::fromProject(std::shared_ptr<const Dataset> dataset,
                                                   const Project& project) {
  return AnnotationDocument(std::move(dataset), project.corrections);
}

void AnnotationDocument::storeIn(Project& project) const {
  project.corrections = corrections_;
}

const std::vector<GtInstance>& AnnotationDocument::source(std::size_t sceneIndex,
                                                          std::size_t viewIndex) const {
  const auto key = std::make_pair(sceneIndex, viewIndex);
  auto it = sourceCache_.find(key);
  if (it == sourceCache_.end())
    it = sourceCache_.emplace(key, dataset_->instances(sceneIndex, viewIndex)).first;
  return it->second;
}

GtInstance AnnotationDocument::effective(GtInstance g, const InstanceEdit& e) {
  if (e.label) {
    g.label = e.label->label;
    g.provenance = e.label->provenance;
  }
  if (e.visibleFraction) g.visibleFraction = e.visibleFraction;
  if (e.pose) {
    g.pose = *e.pose;
    // Pixel counts and boxes belong to the old pose; showing them would mislead. The label and
    // fraction stay until visibility is recomputed, as they may be the user's own choice.
    g.stats.reset();
  }
  return g;
}

std::vector<GtInstance> AnnotationDocument::instances(std::size_t sceneIndex,
                                                      std::size_t viewIndex) const {
  const std::vector<InstanceKey> ks = keys(sceneIndex, viewIndex);
  std::vector<GtInstance> out;
  out.reserve(ks.size());
  for (const InstanceKey& k : ks)
    out.push_back(*instance(k));
  return out;
}

std::vector<InstanceKey> AnnotationDocument::keys(std::size_t sceneIndex,
                                                  std::size_t viewIndex) const {
  const std::vector<GtInstance>& src = source(sceneIndex, viewIndex);
  const SceneInfo& scene = dataset_->scenes()[sceneIndex];
  const int sceneId = scene.id, viewId = scene.views[viewIndex].id;
  std::vector<InstanceKey> out;
  for (const GtInstance& g : src) {
    const InstanceKey k{sceneId, viewId, g.objectId, g.instanceIndex};
    auto it = corrections_.instances.find(k);
    if (it == corrections_.instances.end() || !it->second.removed) out.push_back(k);
  }
  // Added instances sort after every source key of the view: the map is ordered by key, so one
  // range scan over the view's keys finds them.
  const InstanceKey first{sceneId, viewId, std::numeric_limits<int>::min(),
                          std::numeric_limits<int>::min()};
  for (auto it = corrections_.instances.lower_bound(first);
       it != corrections_.instances.end() && it->first.sceneId == sceneId &&
       it->first.viewId == viewId;
       ++it)
    if (it->second.added && !it->second.removed) out.push_back(it->first);
  return out;
}

std::optional<GtInstance> AnnotationDocument::sourceInstance(const InstanceKey& key) const {
  const auto idx = indexOf(key.sceneId, key.viewId);
  if (!idx) return std::nullopt;
  for (const GtInstance& g : source(idx->first, idx->second))
    if (g.objectId == key.objectId && g.instanceIndex == key.instanceIndex) return g;
  return std::nullopt;
}

std::optional<GtInstance> AnnotationDocument::instance(const InstanceKey& key) const {
  auto it = corrections_.instances.find(key);
  if (it == corrections_.instances.end()) return sourceInstance(key);
  const InstanceEdit& e = it->second;
  if (e.removed) return std::nullopt;
  if (e.added) return effective(*e.added, e);
  const std::optional<GtInstance> src = sourceInstance(key);
  if (!src) return std::nullopt;  // a correction of an instance the dataset no longer has
  return effective(*src, e);
}

bool AnnotationDocument::isEdited(const InstanceKey& key) const {
  return corrections_.instances.count(key) > 0;
}

bool AnnotationDocument::isAdded(const InstanceKey& key) const {
  auto it = corrections_.instances.find(key);
  return it != corrections_.instances.end() && it->second.added.has_value();
}

bool AnnotationDocument::isRemoved(const InstanceKey& key) const {
  auto it = corrections_.instances.find(key);
  return it != corrections_.instances.end() && it->second.removed;
}

std::map<InstanceKey, InstanceEdit> AnnotationDocument::editsOf(std::size_t sceneIndex,
                                                                std::size_t viewIndex) const {
  const auto& scenes = dataset_->scenes();
  if (sceneIndex >= scenes.size() || viewIndex >= scenes[sceneIndex].views.size())
    throw Error(dataset_->root(), "no view " + std::to_string(sceneIndex) + "/" +
                                      std::to_string(viewIndex) + " in the dataset");
  const int sceneId = scenes[sceneIndex].id, viewId = scenes[sceneIndex].views[viewIndex].id;
  std::map<InstanceKey, InstanceEdit> out;
  for (const auto& [k, e] : corrections_.instances)
    if (k.sceneId == sceneId && k.viewId == viewId) out.emplace(k, e);
  return out;
}

bool AnnotationDocument::isPromoted(const HypothesisKey& key) const {
  for (const auto& [k, e] : corrections_.instances)
    if (e.fromHypothesis && *e.fromHypothesis == key && !e.removed) return true;
  return false;
}

std::optional<std::pair<std::size_t, std::size_t>> AnnotationDocument::indexOf(int sceneId,
                                                                               int viewId) const {
  auto it = indexOfIds_.find({sceneId, viewId});
  if (it == indexOfIds_.end()) return std::nullopt;
  return it->second;
}

std::optional<Eigen::Isometry3d> AnnotationDocument::cameraToScene(int sceneId, int viewId) const {
  const auto idx = indexOf(sceneId, viewId);
  if (!idx) return std::nullopt;
  return dataset_->scenes()[idx->first].views[idx->second].cameraToScene;
}

int AnnotationDocument::nextInstanceIndex(int sceneId, int viewId, int objectId) const {
  // -1 so that the first instance of an object new to the view gets 0, as BOP numbers them.
  int largest = -1;
  if (const auto idx = indexOf(sceneId, viewId))
    for (const GtInstance& g : source(idx->first, idx->second))
      if (g.objectId == objectId) largest = std::max(largest, g.instanceIndex);
  for (const auto& [k, e] : corrections_.instances)
    if (k.sceneId == sceneId && k.viewId == viewId && k.objectId == objectId)
      largest = std::max(largest, k.instanceIndex);
  return largest + 1;
}

std::vector<std::pair<InstanceKey, Eigen::Isometry3d>> AnnotationDocument::sameInstanceInOtherViews(
    const InstanceKey& key, const Eigen::Isometry3d& pose) const {
  std::vector<std::pair<InstanceKey, Eigen::Isometry3d>> out;
  const auto idx = indexOf(key.sceneId, key.viewId);
  if (!idx) return out;
  const SceneInfo& scene = dataset_->scenes()[idx->first];
  const auto& own = scene.views[idx->second].cameraToScene;
  if (!own) return out;
  const Eigen::Isometry3d sceneFromModel = *own * pose;
  for (std::size_t v = 0; v < scene.views.size(); ++v) {
    const ViewInfo& other = scene.views[v];
    if (v == idx->second || !other.cameraToScene) continue;
    const InstanceKey k{key.sceneId, other.id, key.objectId, key.instanceIndex};
    if (!contains(k)) continue;
    out.emplace_back(k, other.cameraToScene->inverse() * sceneFromModel);
  }
  return out;
}

std::optional<InstanceEdit> AnnotationDocument::edit(const InstanceKey& key) const {
  auto it = corrections_.instances.find(key);
  if (it == corrections_.instances.end()) return std::nullopt;
  return it->second;
}

void AnnotationDocument::setEdit(const InstanceKey& key, std::optional<InstanceEdit> e) {
  if (e)
    corrections_.instances[key] = std::move(*e);
  else
    corrections_.instances.erase(key);
}

void AnnotationDocument::setRejected(const HypothesisKey& key, bool rejected) {
  if (rejected)
    corrections_.rejected.insert(key);
  else
    corrections_.rejected.erase(key);
}

}  // namespace gts
