#include "gts/eval/pose_error.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <opencv2/core.hpp>
#include <opencv2/flann.hpp>

#include "gts/common/error.h"

namespace gts {

namespace {

constexpr double kPi = 3.14159265358979323846;

void requirePoints(const std::vector<Eigen::Vector3d>& points) {
  if (points.empty()) throw Error("pose error: the model has no points");
}

// Over every symmetry S: the largest distance `metric(est p, gt S p)` over the points; the
// smallest of those.
template <typename Metric>
double minOverSymmetriesOfMax(const Eigen::Isometry3d& est, const Eigen::Isometry3d& gt,
                              const std::vector<Eigen::Vector3d>& points,
                              const std::vector<Eigen::Isometry3d>& symmetries, Metric metric) {
  requirePoints(points);
  double best = std::numeric_limits<double>::infinity();
  const std::vector<Eigen::Isometry3d> identity{Eigen::Isometry3d::Identity()};
  for (const Eigen::Isometry3d& s : symmetries.empty() ? identity : symmetries) {
    const Eigen::Isometry3d gtSym = gt * s;
    double worst = 0;
    for (const Eigen::Vector3d& p : points) {
      worst = std::max(worst, metric(est * p, gtSym * p));
      if (worst >= best) break;  // this symmetry cannot be the smallest any more
    }
    best = std::min(best, worst);
  }
  return best;
}

}  // namespace

std::vector<Eigen::Isometry3d> symmetryTransformations(
    const std::vector<Eigen::Isometry3d>& discrete,
    const std::vector<ContinuousSymmetry>& continuous, double maxStep) {
  if (!(maxStep > 0)) throw Error("symmetry discretisation step must be positive");
  std::vector<Eigen::Isometry3d> discreteAll{Eigen::Isometry3d::Identity()};
  discreteAll.insert(discreteAll.end(), discrete.begin(), discrete.end());
  std::vector<Eigen::Isometry3d> rotations;
  for (const ContinuousSymmetry& c : continuous) {
    if (c.axis.norm() < 1e-12) throw Error("continuous symmetry with a zero axis");
    // The farthest vertex sweeps pi * diameter at most per turn; steps of maxStep * diameter.
    const int steps = int(std::ceil(kPi / maxStep));
    const double step = 2.0 * kPi / steps;
    for (int i = 0; i < steps; ++i) {
      // A rotation about the axis through `offset`: p -> R (p - offset) + offset.
      Eigen::Isometry3d r = Eigen::Isometry3d::Identity();
      r.linear() = Eigen::AngleAxisd(i * step, c.axis.normalized()).toRotationMatrix();
      r.translation() = c.offset - r.linear() * c.offset;
      rotations.push_back(r);
    }
  }
  if (rotations.empty()) return discreteAll;
  std::vector<Eigen::Isometry3d> out;
  out.reserve(discreteAll.size() * rotations.size());
  for (const Eigen::Isometry3d& d : discreteAll)
    for (const Eigen::Isometry3d& r : rotations)
      out.push_back(r * d);  // the discrete one first, then the rotation (as the toolkit does)
  return out;
}

double translationError(const Eigen::Isometry3d& est, const Eigen::Isometry3d& gt) {
  return (est.translation() - gt.translation()).norm();
}

double rotationErrorDeg(const Eigen::Isometry3d& est, const Eigen::Isometry3d& gt) {
  const Eigen::Matrix3d d = est.linear() * gt.linear().transpose();
  const double c = std::clamp((d.trace() - 1.0) / 2.0, -1.0, 1.0);
  return std::acos(c) * 180.0 / kPi;
}

double addError(const Eigen::Isometry3d& est, const Eigen::Isometry3d& gt,
                const std::vector<Eigen::Vector3d>& points) {
  requirePoints(points);
  double sum = 0;
  for (const Eigen::Vector3d& p : points)
    sum += (est * p - gt * p).norm();
  return sum / double(points.size());
}

double addsError(const Eigen::Isometry3d& est, const Eigen::Isometry3d& gt,
                 const std::vector<Eigen::Vector3d>& points) {
  requirePoints(points);
  // Nearest neighbours by OpenCV's FLANN: one kd-tree searched exhaustively is exact.
  cv::Mat estPoints(int(points.size()), 3, CV_32F), gtPoints(int(points.size()), 3, CV_32F);
  for (int i = 0; i < int(points.size()); ++i) {
    const Eigen::Vector3d e = est * points[std::size_t(i)], g = gt * points[std::size_t(i)];
    for (int k = 0; k < 3; ++k) {
      estPoints.at<float>(i, k) = float(e[k]);
      gtPoints.at<float>(i, k) = float(g[k]);
    }
  }
  cv::flann::Index index(estPoints, cv::flann::KDTreeIndexParams(1), cvflann::FLANN_DIST_L2);
  cv::Mat indices, squared;
  index.knnSearch(gtPoints, indices, squared, 1, cv::flann::SearchParams(-1));
  // Distances again in double from the indices found (FLANN's are float squares).
  double sum = 0;
  for (int i = 0; i < int(points.size()); ++i) {
    const int j = indices.at<int>(i, 0);
    sum += (gt * points[std::size_t(i)] - est * points[std::size_t(j)]).norm();
  }
  return sum / double(points.size());
}

double mssdError(const Eigen::Isometry3d& est, const Eigen::Isometry3d& gt,
                 const std::vector<Eigen::Vector3d>& points,
                 const std::vector<Eigen::Isometry3d>& symmetries) {
  return minOverSymmetriesOfMax(
      est, gt, points, symmetries,
      [](const Eigen::Vector3d& a, const Eigen::Vector3d& b) { return (a - b).norm(); });
}

double mspdError(const Eigen::Isometry3d& est, const Eigen::Isometry3d& gt,
                 const CameraIntrinsics& camera, const std::vector<Eigen::Vector3d>& points,
                 const std::vector<Eigen::Isometry3d>& symmetries) {
  return minOverSymmetriesOfMax(est, gt, points, symmetries,
                                [&camera](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
                                  return (camera.project(a) - camera.project(b)).norm();
                                });
}

std::vector<double> vsdErrors(const cv::Mat& testDepth, const cv::Mat& estDepth,
                              const cv::Mat& gtDepth, const CameraIntrinsics& camera, double delta,
                              const std::vector<double>& taus) {
  if (testDepth.size() != estDepth.size() || testDepth.size() != gtDepth.size() ||
      testDepth.type() != CV_32F || estDepth.type() != CV_32F || gtDepth.type() != CV_32F)
    throw Error("VSD: the test, estimated and true depth images differ in size or type");
  std::vector<double> distances;  // |dist_gt - dist_est| where both are visible
  long unionCount = 0, interCount = 0;
  for (int y = 0; y < testDepth.rows; ++y) {
    const float* t = testDepth.ptr<float>(y);
    const float* e = estDepth.ptr<float>(y);
    const float* g = gtDepth.ptr<float>(y);
    for (int x = 0; x < testDepth.cols; ++x) {
      if (e[x] <= 0 && g[x] <= 0) continue;
      // Depth to distance from the camera centre along the pixel's ray.
      const double rx = (x - camera.cx) / camera.fx, ry = (y - camera.cy) / camera.fy;
      const double scale = std::sqrt(rx * rx + ry * ry + 1.0);
      const double dt = t[x] * scale, de = e[x] * scale, dg = g[x] * scale;
      const bool noTest = t[x] <= 0;
      const bool visibleGt = g[x] > 0 && (noTest || dg - dt <= delta);
      const bool visibleEst = e[x] > 0 && (noTest || de - dt <= delta || visibleGt);
      if (!visibleGt && !visibleEst) continue;
      ++unionCount;
      if (visibleGt && visibleEst) {
        ++interCount;
        distances.push_back(std::abs(dg - de));
      }
    }
  }
  std::vector<double> errors;
  for (double tau : taus) {
    if (unionCount == 0) {
      errors.push_back(1.0);
      continue;
    }
    long costs = 0;
    for (double d : distances)
      costs += d >= tau;
    errors.push_back(double(costs + (unionCount - interCount)) / double(unionCount));
  }
  return errors;
}

}  // namespace gts
