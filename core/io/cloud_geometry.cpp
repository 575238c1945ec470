// Conversions between organized clouds, depth images and the pinhole camera that made them.
// They live in io because the readers need them to turn a bare PCD into a View.
#include <cmath>
#include <limits>

#include "gts/common/error.h"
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
  LineFit fu, fv;
  for (int r = 0; r < xyz.rows; ++r)
    for (int c = 0; c < xyz.cols; ++c) {
      const cv::Vec3f& p = xyz.at<cv::Vec3f>(r, c);
      if (!valid(p)) continue;
      fu.add(double(p[0]) / p[2], c);
      fv.add(double(p[1]) / p[2], r);
    }
  if (fu.n < 100)
    throw fail("only " + std::to_string(int(fu.n)) +
               " valid points; at least 100 are needed to recover the camera intrinsics");
  CameraIntrinsics k;
  if (!fu.solve(k.fx, k.cx) || !fv.solve(k.fy, k.cy))
    throw fail("the valid points do not spread over the image; cannot recover the intrinsics");
  k.width = xyz.cols;
  k.height = xyz.rows;
  return k;
}

}  // namespace gts
