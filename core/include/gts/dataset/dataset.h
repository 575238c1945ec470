#pragma once
// A dataset opened from disk. Opening reads only the index (which scenes, views, objects and
// where their files are); views and meshes load on demand through bounded caches, so a dataset of
// any size opens fast and never holds all of its views in memory.
#include <Eigen/Core>
#include <cstddef>
#include <filesystem>
#include <list>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "gts/dataset/mesh.h"
#include "gts/dataset/types.h"

namespace gts {

// What a format reader provides to load a dataset's parts lazily.
class DatasetBackend {
 public:
  virtual ~DatasetBackend() = default;
  virtual std::string formatName() const = 0;
  // Images, cloud, intrinsics and ground truth of one view. Throws gts::Error.
  virtual View loadView(const SceneInfo& scene, const ViewInfo& view) const = 0;
  // Only the ground truth of one view (cheap: no images). Throws gts::Error.
  virtual std::vector<GtInstance> loadInstances(const SceneInfo& scene,
                                                const ViewInfo& view) const = 0;
  // The object's mesh (metres). Throws gts::Error when it has none or it is unreadable.
  virtual Mesh loadMesh(const ObjectModel& model) const = 0;
};

class Dataset {
 public:
  Dataset(std::filesystem::path root, std::unique_ptr<DatasetBackend> backend,
          std::vector<ObjectModel> models, std::vector<SceneInfo> scenes);

  const std::filesystem::path& root() const { return root_; }
  std::string format() const { return backend_->formatName(); }
  const std::vector<ObjectModel>& models() const { return models_; }
  const std::vector<SceneInfo>& scenes() const { return scenes_; }
  const ObjectModel* model(int objectId) const;
  std::size_t viewCount() const;

  // How a load uses the cache: Keep loads into it (and makes a cached view the most recent);
  // Peek takes a cached view without making it more recent and loads a missing one without
  // keeping it, so that a walk over every view (a background survey) leaves the views the user
  // looked at last in the cache.
  enum class CacheUse { Keep, Peek };
  // The view, loaded on first use and kept in an LRU cache of cacheCapacity() views.
  // Thread-safe. Throws gts::Error when the view's files are bad.
  std::shared_ptr<const View> view(std::size_t sceneIndex, std::size_t viewIndex,
                                   CacheUse use = CacheUse::Keep) const;
  // The view's ground truth alone (not cached: annotation files are small).
  std::vector<GtInstance> instances(std::size_t sceneIndex, std::size_t viewIndex) const;
  // The object's mesh, loaded once and shared. Throws gts::Error.
  std::shared_ptr<const Mesh> mesh(int objectId) const;

  void setCacheCapacity(std::size_t views);
  std::size_t cacheCapacity() const { return capacity_; }
  std::size_t cachedViewCount() const;

  // Facts about the dataset that are not in the per-view files.
  std::optional<Eigen::Vector3d> gravity;    // in the scene frame, unit length
  std::vector<ImposterPlacement> imposters;  // when the dataset records them (generated ones)
  // What the reader assumed or worked around, in words for the user.
  std::vector<std::string> notes;

 private:
  const SceneInfo& sceneAt(std::size_t sceneIndex) const;
  const ViewInfo& viewAt(std::size_t sceneIndex, std::size_t viewIndex) const;

  std::filesystem::path root_;
  std::unique_ptr<DatasetBackend> backend_;
  std::vector<ObjectModel> models_;
  std::vector<SceneInfo> scenes_;

  mutable std::mutex mutex_;
  std::size_t capacity_ = 8;
  using Key = std::pair<std::size_t, std::size_t>;
  mutable std::list<std::pair<Key, std::shared_ptr<const View>>> lru_;  // most recent first
  mutable std::map<int, std::shared_ptr<const Mesh>> meshes_;
};

}  // namespace gts
