#pragma once
// The observed points a snap works on: the organized cloud cropped to the posed model's
// bounding box, with PCL surface normals, subsampled on a pixel grid. Private to the align
// module.
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <opencv2/core/mat.hpp>

namespace gts::align {

struct ScenePoints {
  std::vector<Eigen::Vector3f> points;   // camera frame, metres
  std::vector<Eigen::Vector3f> normals;  // unit, facing the camera
  int inCrop = 0;                        // finite points inside the crop box (before normals)
};

// Finite points of `cloud` (CV_32FC3) whose model-frame position under `modelToCamera` lies in
// `bounds` grown by `margin`, that have a normal, at most about `maxPoints` of them.
ScenePoints gatherScenePoints(const cv::Mat& cloud, const Eigen::Isometry3d& modelToCamera,
                              const Eigen::AlignedBox3f& bounds, double margin, int maxPoints);

}  // namespace gts::align
