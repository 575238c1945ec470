#include "gts/synth/training_views.h"

#include <cmath>
#include <limits>

#include <pcl/filters/voxel_grid.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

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
  pcl::PointCloud<pcl::PointXYZRGB>::Ptr in(new pcl::PointCloud<pcl::PointXYZRGB>);
  in->reserve(points_.size());
  for (std::size_t i = 0; i < points_.size(); ++i) {
    pcl::PointXYZRGB p;
    p.x = points_[i].x(), p.y = points_[i].y(), p.z = points_[i].z();
    p.b = colors_[i][0], p.g = colors_[i][1], p.r = colors_[i][2];
    in->push_back(p);
  }
  pcl::PointCloud<pcl::PointXYZRGB> out;
  pcl::VoxelGrid<pcl::PointXYZRGB> grid;
  grid.setInputCloud(in);
  grid.setLeafSize(static_cast<float>(leaf), static_cast<float>(leaf), static_cast<float>(leaf));
  grid.filter(out);
  const int n = static_cast<int>(out.size());
  xyz.create(n, 1, CV_32FC3);
  color.create(n, 1, CV_8UC3);
  for (int i = 0; i < n; ++i) {
    const auto& p = out[i];
    xyz.at<cv::Vec3f>(i, 0) = cv::Vec3f(p.x, p.y, p.z);
    color.at<cv::Vec3b>(i, 0) = cv::Vec3b(p.b, p.g, p.r);
  }
}

}  // namespace gts::synth
