#pragma once
// Pinhole camera, OpenCV convention: x right, y down, z forward; pixel centres at integers.
#include <Eigen/Core>

namespace gts {

struct CameraIntrinsics {
  double fx = 525.0, fy = 525.0, cx = 319.5, cy = 239.5;
  int width = 640, height = 480;

  Eigen::Matrix3d matrix() const {
    Eigen::Matrix3d k;
    k << fx, 0, cx, 0, fy, cy, 0, 0, 1;
    return k;
  }
  // Pixel (u, v) of a camera-frame point; z must be > 0.
  Eigen::Vector2d project(const Eigen::Vector3d& p) const {
    return {fx * p.x() / p.z() + cx, fy * p.y() / p.z() + cy};
  }
  // Camera-frame point at pixel (u, v) and depth z.
  Eigen::Vector3d backproject(double u, double v, double z) const {
    return {(u - cx) * z / fx, (v - cy) * z / fy, z};
  }
  // The same camera on a canvas grown by `pad` pixels on every side (for silhouettes that leave
  // the image, as BOP's px_count_all needs).
  CameraIntrinsics padded(int pad) const {
    CameraIntrinsics c = *this;
    c.cx += pad;
    c.cy += pad;
    c.width += 2 * pad;
    c.height += 2 * pad;
    return c;
  }
};

}  // namespace gts
