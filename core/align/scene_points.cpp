#include "scene_points.h"

#include <pcl/features/normal_3d.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <cmath>

#include <opencv2/core.hpp>

namespace gts::align {

namespace {

// A normal is PCL's least-squares plane (PCA) through the pixels on a 5 x 5 grid of every other
// pixel around it: 9 pixels across, about 1.3 cm at 0.8 m with a 525 px focal length. Wide
// enough to average Kinect-like depth noise, narrow enough to keep the faces of a small box
// apart, and computed only where a point is kept, so it costs little.
constexpr int kWindowRadius = 4, kWindowStep = 2;
constexpr int kMinNeighbours = 6;
// A neighbour more than this fraction of the depth nearer or farther lies across a depth edge
// and is left out, so normals at an object's outline are not bent towards the background.
constexpr float kMaxDepthChange = 0.02f;

}  // namespace

ScenePoints gatherScenePoints(const cv::Mat& cloud, const Eigen::Isometry3d& modelToCamera,
                              const Eigen::AlignedBox3f& bounds, double margin, int maxPoints) {
  ScenePoints out;
  const Eigen::Vector3d lo = bounds.min().cast<double>() - Eigen::Vector3d::Constant(margin);
  const Eigen::Vector3d hi = bounds.max().cast<double>() + Eigen::Vector3d::Constant(margin);
  const Eigen::Isometry3d cameraToModel = modelToCamera.inverse();

  // Pass 1: which pixels fall in the crop box, and their bounding rectangle.
  cv::Mat inCrop(cloud.rows, cloud.cols, CV_8U, cv::Scalar(0));
  int u0 = cloud.cols, v0 = cloud.rows, u1 = -1, v1 = -1;
  for (int v = 0; v < cloud.rows; ++v) {
    const cv::Vec3f* row = cloud.ptr<cv::Vec3f>(v);
    unsigned char* mark = inCrop.ptr<unsigned char>(v);
    for (int u = 0; u < cloud.cols; ++u) {
      const cv::Vec3f& p = row[u];
      if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2])) continue;
      const Eigen::Vector3d q = cameraToModel * Eigen::Vector3d(p[0], p[1], p[2]);
      if ((q.array() < lo.array()).any() || (q.array() > hi.array()).any()) continue;
      mark[u] = 1;
      ++out.inCrop;
      u0 = std::min(u0, u);
      u1 = std::max(u1, u);
      v0 = std::min(v0, v);
      v1 = std::max(v1, v);
    }
  }
  if (out.inCrop == 0) return out;

  // The crop's rectangle, grown by the normal window, as an organized PCL cloud.
  const int pad = kWindowRadius;
  const cv::Rect roi = cv::Rect(u0 - pad, v0 - pad, u1 - u0 + 1 + 2 * pad, v1 - v0 + 1 + 2 * pad) &
                       cv::Rect(0, 0, cloud.cols, cloud.rows);
  pcl::PointCloud<pcl::PointXYZ> sub(static_cast<std::uint32_t>(roi.width),
                                     static_cast<std::uint32_t>(roi.height));
  sub.is_dense = false;
  for (int v = 0; v < roi.height; ++v) {
    const cv::Vec3f* row = cloud.ptr<cv::Vec3f>(roi.y + v) + roi.x;
    for (int u = 0; u < roi.width; ++u) {
      pcl::PointXYZ& p = sub.at(u, v);
      p.x = row[u][0];
      p.y = row[u][1];
      p.z = row[u][2];
    }
  }
  auto finite = [](const pcl::PointXYZ& p) {
    return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
  };

  // A pixel grid coarse enough to keep about maxPoints of the crop.
  const int stride = out.inCrop > maxPoints
                         ? static_cast<int>(std::ceil(std::sqrt(double(out.inCrop) / maxPoints)))
                         : 1;
  pcl::Indices window;
  Eigen::Vector4f plane;
  float curvature = 0;
  for (int v = 0; v < roi.height; ++v) {
    if ((roi.y + v) % stride != 0) continue;
    const unsigned char* mark = inCrop.ptr<unsigned char>(roi.y + v) + roi.x;
    for (int u = 0; u < roi.width; ++u) {
      if (!mark[u] || (roi.x + u) % stride != 0) continue;
      const pcl::PointXYZ& centre = sub.at(u, v);
      window.clear();
      for (int dv = -kWindowRadius; dv <= kWindowRadius; dv += kWindowStep) {
        const int y = v + dv;
        if (y < 0 || y >= roi.height) continue;
        for (int du = -kWindowRadius; du <= kWindowRadius; du += kWindowStep) {
          const int x = u + du;
          if (x < 0 || x >= roi.width) continue;
          const pcl::PointXYZ& q = sub.at(x, y);
          if (finite(q) && std::fabs(q.z - centre.z) <= kMaxDepthChange * std::fabs(centre.z))
            window.push_back(y * roi.width + x);
        }
      }
      if (static_cast<int>(window.size()) < kMinNeighbours) continue;  // an outline or a hole
      if (!pcl::computePointNormal(sub, window, plane, curvature)) continue;
      Eigen::Vector3f normal = plane.head<3>();
      if (!normal.allFinite() || normal.squaredNorm() < 1e-12f) continue;
      normal.normalize();
      const Eigen::Vector3f point(centre.x, centre.y, centre.z);
      if (normal.dot(point) > 0) normal = -normal;  // towards the camera at the origin
      out.points.push_back(point);
      out.normals.push_back(normal);
    }
  }
  return out;
}

}  // namespace gts::align
