#pragma once
// A tabletop view for the snap tests and benchmark: an L-shaped object (two boxes, no symmetry
// that a few degrees could confuse) on a table, optionally behind an occluder, seen by the
// 640 x 480 Kinect-like camera from 45 degrees above; the observed cloud is rendered with the
// real renderer, clean or through the generator's sensor model. No GoogleTest in here, so the
// benchmark can use it too.
#include <Eigen/Geometry>
#include <cmath>
#include <memory>
#include <vector>

#include <opencv2/core.hpp>

#include "gts/io/pcd_io.h"
#include "gts/render/primitives.h"
#include "gts/render/renderer.h"
#include "gts/synth/camera_poses.h"
#include "gts/synth/rng.h"
#include "gts/synth/sensor_model.h"

namespace gts::aligntest {

constexpr double kPi = 3.14159265358979323846;

inline Eigen::Isometry3d translation(double x, double y, double z) {
  Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
  p.translation() = Eigen::Vector3d(x, y, z);
  return p;
}

inline void append(Mesh& out, const Mesh& part, const Eigen::Vector3f& offset) {
  const int base = static_cast<int>(out.vertices.size());
  for (std::size_t i = 0; i < part.vertices.size(); ++i) {
    out.vertices.push_back(part.vertices[i] + offset);
    out.normals.push_back(part.normals[i]);
  }
  for (const Eigen::Vector3i& t : part.triangles)
    out.triangles.push_back(t + Eigen::Vector3i::Constant(base));
}

// 12 x 8 x 5 cm base with a 4 x 8 x 7 cm tower on one end: 12 cm tall in all, origin at the
// centre of its bounding box, z up. 24 * subdivisions^2 triangles (about 10k at 20).
inline Mesh makeLShape(int subdivisions = 2) {
  Mesh m;
  append(m, makeBox(0.12f, 0.08f, 0.05f, subdivisions), {0.0f, 0.0f, -0.035f});
  append(m, makeBox(0.04f, 0.08f, 0.07f, subdivisions), {0.04f, 0.0f, 0.025f});
  return m;
}

// Model -> camera pose error: distance between the two model origins (the bounding box centre)
// and the angle of the relative rotation.
struct PoseError {
  double translation = 0, rotationDeg = 0;
};
inline PoseError poseError(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return {(a.translation() - b.translation()).norm(),
          Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle() * 180 / kPi};
}

// `pose` moved by `shift` (camera frame, metres) and turned by `degrees` about `axis` (model
// frame, through the model origin).
inline Eigen::Isometry3d perturb(const Eigen::Isometry3d& pose, const Eigen::Vector3d& shift,
                                 const Eigen::Vector3d& axis, double degrees) {
  Eigen::Isometry3d turn = Eigen::Isometry3d::Identity();
  turn.linear() = Eigen::AngleAxisd(degrees * kPi / 180, axis.normalized()).toRotationMatrix();
  Eigen::Isometry3d out = pose * turn;
  out.translation() += shift;
  return out;
}

struct TableScene {
  CameraIntrinsics camera;  // 640 x 480, f = 525
  Renderer renderer;
  std::shared_ptr<Mesh> object;
  int objectMesh = 0, tableMesh = 0, occluderMesh = 0;
  Eigen::Isometry3d sceneToCamera;
  Eigen::Isometry3d truth;  // the object's model -> camera pose
  Eigen::Isometry3d occluder;

  // `distance`: from the camera to the object's centre, metres.
  explicit TableScene(int subdivisions = 2, double distance = 0.78)
      : object(std::make_shared<Mesh>(makeLShape(subdivisions))) {
    objectMesh = renderer.addMesh(object);
    tableMesh = renderer.addMesh(std::make_shared<Mesh>(makePlane(1.2f, 1.2f)));
    occluderMesh = renderer.addMesh(std::make_shared<Mesh>(makeBox(0.05f, 0.05f, 0.2f)));
    // 45 degrees above the table.
    const Eigen::Vector3d target(0.0, 0.0, 0.05);
    const Eigen::Vector3d eye = target + distance * Eigen::Vector3d(0, -1, 1).normalized();
    sceneToCamera = synth::lookAt(eye, target).inverse();
    Eigen::Isometry3d objectToScene = translation(0.0, 0.0, 0.06);
    objectToScene.rotate(Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()));
    truth = sceneToCamera * objectToScene;
    // Stands between the camera and the object's left half.
    occluder = sceneToCamera * translation(-0.03, -0.16, 0.1);
  }

  std::vector<RenderInstance> items(bool occluded) const {
    std::vector<RenderInstance> out{{tableMesh, sceneToCamera}, {objectMesh, truth}};
    if (occluded) out.push_back({occluderMesh, occluder});
    return out;
  }
  RenderOutput render(bool occluded) const {
    RenderOptions o;
    o.normals = true;
    return renderer.render(camera, items(occluded), o);
  }
  // The observed cloud: exact when `noiseSeed` is 0, else through the Kinect-like sensor model
  // (axial noise, disparity quantization, lost edges and grazing surfaces).
  cv::Mat cloud(bool occluded, std::uint64_t noiseSeed = 0) const {
    const RenderOutput clean = render(occluded);
    if (noiseSeed == 0) return cloudFromDepth(clean.depth, camera);
    synth::Rng rng(noiseSeed);
    return cloudFromDepth(synth::simulateDepth(clean, camera, synth::SensorModel{}, rng), camera);
  }
  // Fraction of the object's silhouette that the occluder hides.
  double occludedFraction() const {
    RenderOptions o;
    const RenderOutput alone = renderer.render(camera, {{objectMesh, truth}}, o);
    const RenderOutput all = renderer.render(camera, items(true), o);
    int silhouette = 0, seen = 0;
    for (int v = 0; v < camera.height; ++v)
      for (int u = 0; u < camera.width; ++u) {
        if (alone.instanceId.at<int>(v, u) < 0) continue;
        ++silhouette;
        if (all.instanceId.at<int>(v, u) == 1) ++seen;
      }
    return silhouette ? 1.0 - double(seen) / silhouette : 0.0;
  }
};

}  // namespace gts::aligntest
