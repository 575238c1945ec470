#include "gts/synth/camera_poses.h"

#include <cmath>

namespace gts::synth {

namespace {
constexpr double kPi = 3.14159265358979323846;
}

Eigen::Isometry3d lookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target, double roll) {
  const Eigen::Vector3d z = (target - eye).normalized();
  Eigen::Vector3d up(0, 0, 1);
  if (std::fabs(z.dot(up)) > 0.999) up = Eigen::Vector3d(0, 1, 0);
  // x = forward x up points right; y = forward x right points down (OpenCV camera).
  const Eigen::Vector3d x = z.cross(up).normalized();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Matrix3d r;
  r.col(0) = x;
  r.col(1) = y;
  r.col(2) = z;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = r * Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  pose.translation() = eye;
  return pose;
}

std::vector<Eigen::Isometry3d> trainingViewPoses(int count, const Eigen::Vector3d& target,
                                                 double distance) {
  std::vector<Eigen::Isometry3d> poses;
  if (count <= 0) return poses;
  const int ringViews = count - 1;  // the last view looks from the top
  const int rings = ringViews >= 6 ? 3 : (ringViews > 0 ? 1 : 0);
  const double elevations[3] = {15.0, 40.0, 65.0};
  for (int ring = 0; ring < rings; ++ring) {
    // Spread the remainder over the lower rings, where an object shows most of its sides.
    const int n = ringViews / rings + (ring < ringViews % rings ? 1 : 0);
    const double el = (rings == 1 ? 30.0 : elevations[ring]) * kPi / 180.0;
    // Offset alternate rings by half a step so their views interleave.
    const double offset = ring % 2 ? kPi / n : 0.0;
    for (int k = 0; k < n; ++k) {
      const double az = offset + 2 * kPi * k / n;
      const Eigen::Vector3d eye =
          target + distance * Eigen::Vector3d(std::cos(el) * std::cos(az),
                                              std::cos(el) * std::sin(az), std::sin(el));
      poses.push_back(lookAt(eye, target));
    }
  }
  poses.push_back(lookAt(target + Eigen::Vector3d(0, 0, distance), target));
  return poses;
}

CameraIntrinsics testIntrinsics(int width, int height) {
  CameraIntrinsics k;
  const double s = width / 640.0;
  k.fx = k.fy = 525.0 * s;
  k.cx = (width - 1) / 2.0;
  k.cy = (height - 1) / 2.0;
  k.width = width;
  k.height = height;
  return k;
}

}  // namespace gts::synth
