#include "gts/synth/training_views.h"

#include <cmath>
#include <limits>

#include "gts/io/pcd_io.h"
#include "gts/synth/camera_poses.h"

namespace gts::synth {

std::vector<Eigen::Isometry3d> objectTrainingPoses(const ObjectSpec& object, int count) {
  const double diameter = object.mesh->diameter();
  // The vertical field of view at 525 px focal spans 0.91 z; the object should take ~60 %.
  const double distance = std::max(0.55, diameter / (0.6 * 0.914));
  return trainingViewPoses(count, Eigen::Vector3d(0, 0, 0.5 * object.height), distance);
}

TrainingViewData renderTrainingView(const Renderer& renderer, int mesh, const CameraIntrinsics& k,
                                    const Eigen::Isometry3d& cameraToObject,
                                    const SensorModel& sensor, Rng& rng) {
  RenderOptions opt;
  opt.depth = opt.instanceId = opt.normals = opt.color = true;
  const RenderOutput clean =
      renderer.render(k, {RenderInstance{mesh, cameraToObject.inverse()}}, opt);
  // A head light from above the camera, so all training views are lit alike.
  const Eigen::Vector3d light = Eigen::Vector3d(0.3, -0.8, -1.0).normalized();
  TrainingViewData v;
  v.intrinsics = k;
  v.cameraToObject = cameraToObject;
  const cv::Mat depth = simulateDepth(clean, k, sensor, rng);
  v.color = shadeColor(clean, light, sensor, 1.0, cv::Vec3b(0, 0, 0), false, rng);
  v.cloud = cloudFromDepth(depth, k);
  for (int y = 0; y < depth.rows; ++y) {
    const float* d = depth.ptr<float>(y);
    const int* id = clean.instanceId.ptr<int>(y);
    for (int x = 0; x < depth.cols; ++x)
      if (d[x] > 0 && id[x] == 0) v.objectIndices.push_back(y * depth.cols + x);
  }
  return v;
}

void ModelCloudBuilder::add(const TrainingViewData& view) {
  const Eigen::Isometry3f t = view.cameraToObject.cast<float>();
  for (int idx : view.objectIndices) {
    const int y = idx / view.cloud.cols, x = idx % view.cloud.cols;
    const cv::Vec3f p = view.cloud.at<cv::Vec3f>(y, x);
    if (!std::isfinite(p[2])) continue;
    points_.push_back(t * Eigen::Vector3f(p[0], p[1], p[2]));
    colors_.push_back(view.color.at<cv::Vec3b>(y, x));
  }
}

void ModelCloudBuilder::build(double leaf, cv::Mat& xyz, cv::Mat& color) const {
  const OrganizedCloud c = voxelGridCloud(points_, colors_, leaf);
  xyz = c.xyz;
  color = c.color;
}

}  // namespace gts::synth
