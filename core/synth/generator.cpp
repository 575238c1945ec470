#include "gts/synth/generator.h"

#include "gts/io/pcd_io.h"
#include "gts/synth/camera_poses.h"
#include "gts/synth/meshes.h"
#include "gts/synth/textures.h"

namespace gts::synth {

SynthContext::SynthContext(const SynthOptions& options)
    : options_(options), sensor_(SensorModel::byName(options.sensor)) {
  const PhotoLibrary photos(options.texturesDir);
  catalogue_ = buildCatalogue(options, photos);
  for (const auto& o : catalogue_)
    meshes_.push_back(renderer_.addMesh(o.mesh));
}

CameraIntrinsics SynthContext::testCamera() const {
  return testIntrinsics(options_.testWidth, options_.testHeight);
}

CameraIntrinsics SynthContext::trainingCamera() const {
  return testIntrinsics(options_.trainWidth, options_.trainHeight);
}

std::vector<RenderItem> SynthContext::sceneItems(const SceneLayout& layout) {
  int table = -1;
  for (const auto& [scene, handle] : tables_)
    if (scene == layout.sceneId) table = handle;
  if (table < 0) {
    auto mesh = std::make_shared<Mesh>(makeTableMesh(layout.tableSize));
    Rng rng(layout.tableSeed);
    mesh->texture = makeTableTexture(rng, 1024);
    table = renderer_.addMesh(mesh);
    tables_.emplace_back(layout.sceneId, table);
  }
  std::vector<RenderItem> items;
  RenderItem t;
  t.mesh = table;
  const float s = static_cast<float>(layout.tableSize / 2);
  t.bounds = Eigen::AlignedBox3d(Eigen::Vector3d(-s, -s, 0), Eigen::Vector3d(s, s, 0));
  items.push_back(t);
  for (const auto& p : layout.placements) {
    const ObjectSpec& o = catalogue_[p.object];
    RenderItem it;
    it.mesh = meshes_[p.object];
    it.modelToScene = p.modelToScene;
    it.bounds = o.bounds();
    it.groundTruth = !o.imposter;
    it.objectId = o.id;
    it.instanceIndex = p.instanceIndex;
    items.push_back(it);
  }
  return items;
}

View SynthContext::testView(const SceneLayout& layout, const std::vector<RenderItem>& items,
                            int viewIndex) const {
  const CameraIntrinsics k = testCamera();
  const Eigen::Isometry3d& cameraToScene = layout.cameraToScene[viewIndex];
  // One stream per view: views can be made in any order or in parallel with the same result.
  Rng rng(mixSeed(options_.seed, tag(Stream::View), static_cast<std::uint64_t>(layout.sceneId),
                  static_cast<std::uint64_t>(viewIndex)));
  SceneViewRender r = renderSceneView(renderer_, items, k, cameraToScene, true);
  View v;
  v.sceneId = layout.sceneId;
  v.viewId = viewIndex;
  v.intrinsics = k;
  v.cameraToScene = cameraToScene;
  v.depth = simulateDepth(r.clean, k, sensor_, rng);
  const Eigen::Vector3d light = cameraToScene.linear().transpose() * layout.lightDirection;
  // Nothing behind the table is in range: a dim, slightly blue room.
  v.color = shadeColor(r.clean, light, sensor_, layout.exposure, cv::Vec3b(52, 45, 40), true, rng);
  v.cloud = cloudFromDepth(v.depth, k);
  countValidDepth(r, v.depth);
  v.instances = std::move(r.instances);
  v.masks = std::move(r.masks);
  v.masksVisib = std::move(r.masksVisib);
  return v;
}

TrainingViewData SynthContext::trainingView(int object, int viewIndex,
                                            const Eigen::Isometry3d& cameraToObject) const {
  Rng rng(mixSeed(options_.seed, tag(Stream::TrainingView), static_cast<std::uint64_t>(object),
                  static_cast<std::uint64_t>(viewIndex)));
  return renderTrainingView(renderer_, meshes_[object], trainingCamera(), cameraToObject, sensor_,
                            rng);
}

}  // namespace gts::synth
