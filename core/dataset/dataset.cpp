#include "gts/dataset/dataset.h"

#include "gts/common/error.h"

namespace gts {

Dataset::Dataset(std::filesystem::path root, std::unique_ptr<DatasetBackend> backend,
                 std::vector<ObjectModel> models, std::vector<SceneInfo> scenes)
    : root_(std::move(root)),
      backend_(std::move(backend)),
      models_(std::move(models)),
      scenes_(std::move(scenes)) {}

const ObjectModel* Dataset::model(int objectId) const {
  for (const auto& m : models_)
    if (m.id == objectId) return &m;
  return nullptr;
}

std::size_t Dataset::viewCount() const {
  std::size_t n = 0;
  for (const auto& s : scenes_)
    n += s.views.size();
  return n;
}

const SceneInfo& Dataset::sceneAt(std::size_t sceneIndex) const {
  if (sceneIndex >= scenes_.size())
    throw Error(root_, "scene index " + std::to_string(sceneIndex) + " out of range (" +
                           std::to_string(scenes_.size()) + " scenes)");
  return scenes_[sceneIndex];
}

const ViewInfo& Dataset::viewAt(std::size_t sceneIndex, std::size_t viewIndex) const {
  const SceneInfo& s = sceneAt(sceneIndex);
  if (viewIndex >= s.views.size())
    throw Error(s.folder, "view index " + std::to_string(viewIndex) + " out of range (" +
                              std::to_string(s.views.size()) + " views)");
  return s.views[viewIndex];
}

std::shared_ptr<const View> Dataset::view(std::size_t sceneIndex, std::size_t viewIndex) const {
  const Key key{sceneIndex, viewIndex};
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (auto it = lru_.begin(); it != lru_.end(); ++it) {
      if (it->first == key) {
        lru_.splice(lru_.begin(), lru_, it);
        return lru_.front().second;
      }
    }
  }
  // Load outside the lock so that other threads can use the cache meanwhile.
  auto loaded = std::make_shared<const View>(
      backend_->loadView(sceneAt(sceneIndex), viewAt(sceneIndex, viewIndex)));
  std::lock_guard<std::mutex> lock(mutex_);
  for (auto it = lru_.begin(); it != lru_.end(); ++it)
    if (it->first == key) return it->second;  // another thread was faster
  lru_.emplace_front(key, loaded);
  while (lru_.size() > capacity_)
    lru_.pop_back();
  return loaded;
}

std::vector<GtInstance> Dataset::instances(std::size_t sceneIndex, std::size_t viewIndex) const {
  return backend_->loadInstances(sceneAt(sceneIndex), viewAt(sceneIndex, viewIndex));
}

std::shared_ptr<const Mesh> Dataset::mesh(int objectId) const {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = meshes_.find(objectId);
    if (it != meshes_.end()) return it->second;
  }
  const ObjectModel* m = model(objectId);
  if (!m) throw Error(root_, "no object with id " + std::to_string(objectId));
  auto mesh = std::make_shared<const Mesh>(backend_->loadMesh(*m));
  std::lock_guard<std::mutex> lock(mutex_);
  return meshes_.emplace(objectId, mesh).first->second;
}

void Dataset::setCacheCapacity(std::size_t views) {
  std::lock_guard<std::mutex> lock(mutex_);
  capacity_ = views == 0 ? 1 : views;
  while (lru_.size() > capacity_)
    lru_.pop_back();
}

std::size_t Dataset::cachedViewCount() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return lru_.size();
}

}  // namespace gts
