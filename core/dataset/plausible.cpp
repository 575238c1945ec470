#include "gts/dataset/plausible.h"

#include <cmath>

#include "gts/common/numbers.h"

namespace gts {
namespace {

std::string num(double v) {
  return formatGeneral(v, 6);
}

}  // namespace

std::string problemWithRenderCamera(const CameraIntrinsics& k) {
  if (k.width < 1 || k.height < 1 || k.width > kMaxImageSide || k.height > kMaxImageSide)
    return "image size " + std::to_string(k.width) + "x" + std::to_string(k.height) +
           " is not plausible (1 to " + std::to_string(kMaxImageSide) + " pixels a side)";
  if (!std::isfinite(k.fx) || !std::isfinite(k.fy) || !(k.fx >= 1) || !(k.fy >= 1) ||
      k.fx > kMaxFocalLength || k.fy > kMaxFocalLength)
    return "focal lengths fx " + num(k.fx) + ", fy " + num(k.fy) + " are not plausible (1 to " +
           num(kMaxFocalLength) + " pixels)";
  constexpr double kFar = 1e7;  // pixels: (u - cx) / fx stays far from float's range
  if (!(std::abs(k.cx) <= kFar) || !(std::abs(k.cy) <= kFar))
    return "principal point (" + num(k.cx) + ", " + num(k.cy) + ") is not plausible";
  return {};
}

std::string problemWithIntrinsics(const CameraIntrinsics& k) {
  std::string problem = problemWithRenderCamera(k);
  if (!problem.empty()) return problem;
  // A principal point a whole image away from the image is no camera anyone calibrated.
  if (!std::isfinite(k.cx) || !std::isfinite(k.cy) || std::abs(k.cx - k.width / 2.0) > k.width ||
      std::abs(k.cy - k.height / 2.0) > k.height)
    return "principal point (" + num(k.cx) + ", " + num(k.cy) + ") is not plausible for a " +
           std::to_string(k.width) + "x" + std::to_string(k.height) + " image";
  return {};
}

std::string problemWithPose(const Eigen::Isometry3d& pose) {
  const Eigen::Matrix4d& m = pose.matrix();
  if (!m.allFinite()) return "the pose has a non-finite entry";
  if (m.row(3).head<3>().cwiseAbs().maxCoeff() > 1e-6 || std::abs(m(3, 3) - 1) > 1e-6)
    return "the last row of the pose is not 0 0 0 1";
  const Eigen::Matrix3d r = m.topLeftCorner<3, 3>();
  const double orthoError = (r.transpose() * r - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (orthoError > 1e-3 || r.determinant() < 0)
    return "the rotation of the pose is not a rotation (error " + num(orthoError) + ")";
  const double distance = m.topRightCorner<3, 1>().norm();
  if (distance > kMaxPlausibleDistance)
    return "the translation of the pose is " + num(distance) + " m long (more than " +
           num(kMaxPlausibleDistance) + " m is not a plausible scene)";
  return {};
}

std::string problemWithMesh(const Mesh& mesh) {
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    const Eigen::Vector3f& v = mesh.vertices[i];
    if (!v.allFinite()) return "vertex " + std::to_string(i) + " is not finite";
    if (v.cast<double>().norm() > kMaxPlausibleDistance)
      return "vertex " + std::to_string(i) + " is " + num(v.cast<double>().norm()) +
             " m from the object's origin (more than " + num(kMaxPlausibleDistance) +
             " m is not a plausible object)";
  }
  const long long n = static_cast<long long>(mesh.vertices.size());
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k)
      if (mesh.triangles[t][k] < 0 || mesh.triangles[t][k] >= n)
        return "triangle " + std::to_string(t) + " refers to vertex " +
               std::to_string(mesh.triangles[t][k]) + " of " + std::to_string(n);
  return {};
}

std::string problemWithDirection(const Eigen::Vector3d& d) {
  if (!d.allFinite()) return "the direction has a non-finite component";
  if (!(d.norm() > 1e-9)) return "the direction is zero";
  return {};
}

}  // namespace gts
