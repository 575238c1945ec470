// Conversions between organized clouds, depth images and the pinhole camera that made them.
// They live in io because the readers need them to turn a bare PCD into a View.
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <pcl/filters/voxel_grid.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "gts/common/error.h"
#include "gts/dataset/plausible.h"
#include "gts/io/pcd_io.h"

namespace gts {
namespace {

bool valid(const cv::Vec3f& p) {
  return std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]) && p[2] > 0;
}

// Running sums for the fit of one pixel coordinate t against one ratio a = x/z (or y/z).
// Sums are taken about a first sample, so 300 000 points with a in [-0.6, 0.6] and t in
// [0, 640] lose no precision to cancellation.
struct LineFit {
  double a0 = 0, t0 = 0;
  double n = 0, sa = 0, st = 0, saa = 0, sat = 0;
  void add(double a, double t) {
    if (n == 0) a0 = a, t0 = t;
    a -= a0;
    t -= t0;
    n += 1;
    sa += a;
    st += t;
    saa += a * a;
    sat += a * t;
  }
  // slope and intercept of t = slope * a + intercept; false when a does not vary.
  bool solve(double& slope, double& intercept) const {
    const double var = saa - sa * sa / n;
    if (!(var > 1e-12 * n)) return false;
    slope = (sat - sa * st / n) / var;
    intercept = (st - slope * sa) / n + t0 - slope * a0;
    return true;
  }
};

double median(std::vector<double>& v) {
  std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(v.size() / 2), v.end());
  return v[v.size() / 2];
}

}  // namespace

cv::Mat depthFromCloud(const cv::Mat& xyz) {
  cv::Mat depth(xyz.size(), CV_32F, cv::Scalar(0));
  for (int r = 0; r < xyz.rows; ++r)
    for (int c = 0; c < xyz.cols; ++c) {
      const cv::Vec3f& p = xyz.at<cv::Vec3f>(r, c);
      if (valid(p)) depth.at<float>(r, c) = p[2];
    }
  return depth;
}

cv::Mat cloudFromDepth(const cv::Mat& depth, const CameraIntrinsics& k) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  cv::Mat xyz(depth.size(), CV_32FC3, cv::Scalar(nan, nan, nan));
  for (int r = 0; r < depth.rows; ++r)
    for (int c = 0; c < depth.cols; ++c) {
      const float z = depth.at<float>(r, c);
      if (!(z > 0) || !std::isfinite(z)) continue;
      const Eigen::Vector3d p = k.backproject(c, r, z);
      xyz.at<cv::Vec3f>(r, c) = cv::Vec3f(float(p.x()), float(p.y()), float(p.z()));
    }
  return xyz;
}

CameraIntrinsics intrinsicsFromCloud(const cv::Mat& xyz, const std::filesystem::path& file) {
  const auto fail = [&](const std::string& problem) {
    return file.empty() ? Error("cloud: " + problem) : Error(file, problem);
  };
  if (xyz.type() != CV_32FC3) throw fail("cloud is not CV_32FC3, cannot fit intrinsics");
  // One sample per valid point: its ratios x/z, y/z and its pixel. A ratio beyond 10 (84 degrees
  // off the axis) is no pixel of a pinhole camera, so such points take no part.
  struct Sample {
    double a, b;
    int u, v;
  };
  std::vector<Sample> samples;
  samples.reserve(std::size_t(xyz.total()));
  for (int r = 0; r < xyz.rows; ++r)
    for (int c = 0; c < xyz.cols; ++c) {
      const cv::Vec3f& p = xyz.at<cv::Vec3f>(r, c);
      if (!valid(p)) continue;
      const double a = double(p[0]) / p[2], b = double(p[1]) / p[2];
      if (std::abs(a) <= 10 && std::abs(b) <= 10) samples.push_back({a, b, c, r});
    }
  if (samples.size() < 100)
    throw fail("only " + std::to_string(samples.size()) +
               " valid points; at least 100 are needed to recover the camera intrinsics");
  // A first estimate that a minority of corrupt points cannot move: neighbouring pixels of a
  // pinhole camera differ by 1/fx in x/z (1/fy in y/z), so fx is the median of the inverse
  // steps, and cx the median of u - fx x/z. (A least-squares fit of all points would follow a
  // single point at x = 1e30.)
  // On a full frame the medians are taken over every 4th sample (still tens of thousands): the
  // same estimate to a fraction of a pixel, which is all the inlier test below needs, at a
  // quarter of the cost - this runs on every view load. Small clouds use every sample.
  const std::size_t kStride = samples.size() > 20000 ? 4 : 1;
  CameraIntrinsics k;
  {
    std::vector<double> inverseU, inverseV;
    inverseU.reserve(samples.size() / kStride + 1);
    inverseV.reserve(samples.size() / kStride + 1);
    std::vector<int> at(std::size_t(xyz.total()), -1);  // sample of each pixel
    for (std::size_t i = 0; i < samples.size(); ++i)
      at[std::size_t(samples[i].v) * std::size_t(xyz.cols) + std::size_t(samples[i].u)] = int(i);
    for (std::size_t s = 0; s < samples.size(); s += kStride) {
      const Sample& q = samples[s];
      const std::size_t p = std::size_t(q.v) * std::size_t(xyz.cols) + std::size_t(q.u);
      if (q.u + 1 < xyz.cols && at[p + 1] >= 0) {
        const double d = samples[std::size_t(at[p + 1])].a - q.a;
        if (d > 0) inverseU.push_back(1 / d);
      }
      if (q.v + 1 < xyz.rows && at[p + std::size_t(xyz.cols)] >= 0) {
        const double d = samples[std::size_t(at[p + std::size_t(xyz.cols)])].b - q.b;
        if (d > 0) inverseV.push_back(1 / d);
      }
    }
    if (inverseU.size() < 50 / kStride || inverseV.size() < 50 / kStride)
      throw fail("the valid points do not spread over the image; cannot recover the intrinsics");
    k.fx = median(inverseU);
    k.fy = median(inverseV);
    std::vector<double> cu, cv;
    cu.reserve(samples.size() / kStride + 1);
    cv.reserve(samples.size() / kStride + 1);
    for (std::size_t s = 0; s < samples.size(); s += kStride) {
      const Sample& q = samples[s];
      cu.push_back(q.u - k.fx * q.a);
      cv.push_back(q.v - k.fy * q.b);
    }
    k.cx = median(cu);
    k.cy = median(cv);
  }
  // Then least squares on the points within a pixel of where the camera puts them, twice.
  std::vector<char> inlier(samples.size(), 0);
  for (int round = 0; round < 3; ++round) {
    std::size_t inliers = 0;
    for (std::size_t i = 0; i < samples.size(); ++i) {
      const Sample& q = samples[i];
      const double du = k.fx * q.a + k.cx - q.u, dv = k.fy * q.b + k.cy - q.v;
      inlier[i] = du * du + dv * dv <= 1.0;
      inliers += inlier[i];
    }
    if (inliers < samples.size() / 2)
      throw fail("only " + std::to_string(inliers) + " of " + std::to_string(samples.size()) +
                 " valid points lie where one pinhole camera would see them; the cloud is not "
                 "organized in camera coordinates (or is corrupt)");
    if (round == 2) break;
    LineFit fu, fv;
    for (std::size_t i = 0; i < samples.size(); ++i)
      if (inlier[i]) {
        fu.add(samples[i].a, samples[i].u);
        fv.add(samples[i].b, samples[i].v);
      }
    if (!fu.solve(k.fx, k.cx) || !fv.solve(k.fy, k.cy))
      throw fail("the valid points do not spread over the image; cannot recover the intrinsics");
  }
  k.width = xyz.cols;
  k.height = xyz.rows;
  const std::string problem = problemWithIntrinsics(k);
  if (!problem.empty()) throw fail("camera recovered from the cloud: " + problem);
  return k;
}

OrganizedCloud voxelGridCloud(const std::vector<Eigen::Vector3f>& points,
                              const std::vector<cv::Vec3b>& colors, double leaf) {
  pcl::PointCloud<pcl::PointXYZRGB>::Ptr in(new pcl::PointCloud<pcl::PointXYZRGB>);
  in->reserve(points.size());
  for (std::size_t i = 0; i < points.size() && i < colors.size(); ++i) {
    pcl::PointXYZRGB p;
    p.x = points[i].x(), p.y = points[i].y(), p.z = points[i].z();
    p.b = colors[i][0], p.g = colors[i][1], p.r = colors[i][2];
    in->push_back(p);
  }
  pcl::PointCloud<pcl::PointXYZRGB> out;
  pcl::VoxelGrid<pcl::PointXYZRGB> grid;
  grid.setInputCloud(in);
  grid.setLeafSize(static_cast<float>(leaf), static_cast<float>(leaf), static_cast<float>(leaf));
  grid.filter(out);
  OrganizedCloud c;
  const int n = static_cast<int>(out.size());
  c.xyz.create(n, 1, CV_32FC3);
  c.color.create(n, 1, CV_8UC3);
  for (int i = 0; i < n; ++i) {
    const auto& p = out[std::size_t(i)];
    c.xyz.at<cv::Vec3f>(i, 0) = cv::Vec3f(p.x, p.y, p.z);
    c.color.at<cv::Vec3b>(i, 0) = cv::Vec3b(p.b, p.g, p.r);
  }
  return c;
}

}  // namespace gts
