#include "gts/dataset/dataset.h"

#include "gts/common/error.h"
#include "gts/dataset/plausible.h"

namespace gts {

namespace {

// The file a view's errors are about: its cloud (TUW, PCD folder), else its depth image (BOP).
const std::filesystem::path& fileOf(const ViewInfo& v) {
  return !v.cloud.empty() ? v.cloud : !v.depth.empty() ? v.depth : v.color;
}

void checkInstances(const std::vector<GtInstance>& instances, const ViewInfo& info) {
  for (const GtInstance& g : instances) {
    const std::string problem = problemWithPose(g.pose);
    if (!problem.empty())
      throw Error(fileOf(info), "ground truth of object " + std::to_string(g.objectId) + " #" +
                                    std::to_string(g.instanceIndex) + ": " + problem);
  }
}

// What every reader should have refused already; checked once more here, because what passes
// reaches the renderer, and a bad camera or pose there would abort the program.
void checkView(const View& v, const ViewInfo& info) {
  std::string problem = problemWithIntrinsics(v.intrinsics);
  if (!problem.empty()) throw Error(fileOf(info), "camera: " + problem);
  if (v.cameraToScene && !(problem = problemWithPose(*v.cameraToScene)).empty())
    throw Error(fileOf(info), "camera pose: " + problem);
  checkInstances(v.instances, info);
}

}  // namespace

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

std::shared_ptr<const View> Dataset::view(std::size_t sceneIndex, std::size_t viewIndex,
                                          CacheUse use) const {
  const Key key{sceneIndex, viewIndex};
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (auto it = lru_.begin(); it != lru_.end(); ++it) {
      if (it->first == key) {
        if (use == CacheUse::Peek) return it->second;
        lru_.splice(lru_.begin(), lru_, it);
        return lru_.front().second;
      }
    }
  }
  // Load outside the lock so that other threads can use the cache meanwhile.
  const ViewInfo& info = viewAt(sceneIndex, viewIndex);
  auto loaded = std::make_shared<const View>(backend_->loadView(sceneAt(sceneIndex), info));
  checkView(*loaded, info);
  if (use == CacheUse::Peek) return loaded;
  std::lock_guard<std::mutex> lock(mutex_);
  for (auto it = lru_.begin(); it != lru_.end(); ++it)
    if (it->first == key) return it->second;  // another thread was faster
  lru_.emplace_front(key, loaded);
  while (lru_.size() > capacity_)
    lru_.pop_back();
  return loaded;
}

std::vector<GtInstance> Dataset::instances(std::size_t sceneIndex, std::size_t viewIndex) const {
  const ViewInfo& info = viewAt(sceneIndex, viewIndex);
  std::vector<GtInstance> out = backend_->loadInstances(sceneAt(sceneIndex), info);
  checkInstances(out, info);
  return out;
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
  const std::string problem = problemWithMesh(*mesh);
  if (!problem.empty())
    throw Error(m->meshFile.empty() ? root_ : m->meshFile,
                "mesh of object " + std::to_string(objectId) + ": " + problem);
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
