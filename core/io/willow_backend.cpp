#include "willow_backend.h"

#include <algorithm>

#include "gts/common/error.h"
#include "gts/common/numbers.h"
#include "gts/io/mesh_io.h"
#include "gts/io/pcd_io.h"
#include "willow_layout.h"

namespace fs = std::filesystem;

namespace gts::detail {
namespace {

// TUW occlusion files hold the occluded fraction; we keep the visible one.
double visibleFractionFrom(const fs::path& file) {
  const std::vector<double> v = readNumbers(file);
  if (v.size() != 1)
    throw Error(file, "holds " + std::to_string(v.size()) +
                          " numbers; an occlusion file holds one (the occluded fraction)");
  // Tolerate rounding just outside [0, 1]; anything further out is not a fraction.
  if (v[0] < -1e-6 || v[0] > 1 + 1e-6)
    throw Error(file, "occluded fraction " + formatNumber(v[0]) + " is outside [0, 1]");
  return std::min(1.0, std::max(0.0, 1.0 - v[0]));
}

}  // namespace

View WillowBackend::loadView(const SceneInfo& scene, const ViewInfo& info) const {
  View view;
  view.sceneId = scene.id;
  view.viewId = info.id;
  OrganizedCloud cloud = readOrganizedPcd(info.cloud);
  view.intrinsics = info.intrinsics ? *info.intrinsics : intrinsicsFromCloud(cloud.xyz, info.cloud);
  view.depth = depthFromCloud(cloud.xyz);
  view.cloud = std::move(cloud.xyz);
  view.color = std::move(cloud.color);
  view.cameraToScene = info.cameraToScene;
  view.instances = loadInstances(scene, info);
  return view;
}

std::vector<GtInstance> WillowBackend::loadInstances(const SceneInfo& scene,
                                                     const ViewInfo& info) const {
  std::vector<GtInstance> out;
  auto it = annotations_.find(info.cloud);
  if (it == annotations_.end()) return out;
  for (const WillowAnnotationFiles& a : it->second) {
    GtInstance inst;
    inst.objectId = a.objectId;
    inst.instanceIndex = a.instanceIndex;
    inst.pose = readPoseFile(a.pose);
    if (!a.occlusion.empty()) inst.visibleFraction = visibleFractionFrom(a.occlusion);
    inst.provenance = Provenance::Source;
    sidecar_.apply(scene.id, info.id, inst);
    out.push_back(inst);
  }
  return out;
}

Mesh WillowBackend::loadMesh(const ObjectModel& model) const {
  if (model.meshFile.empty()) {
    const std::string problem =
        "object " + std::to_string(model.id) + " (" + model.name +
        ") has no mesh file: the TUW layout gives only its model cloud; put a mesh.ply (or any "
        ".ply / .obj) in the object's folder";
    if (model.cloudFile.empty()) throw Error(problem);
    throw Error(model.cloudFile.parent_path(), problem);
  }
  return readMesh(model.meshFile);
}

}  // namespace gts::detail
