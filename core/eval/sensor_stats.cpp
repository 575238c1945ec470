#include "gts/eval/sensor_stats.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <set>

#include <pcl/ModelCoefficients.h>
#include <pcl/point_types.h>
#include <pcl/sample_consensus/method_types.h>
#include <pcl/sample_consensus/model_types.h>
#include <pcl/segmentation/sac_segmentation.h>
#include <opencv2/imgproc.hpp>

#include "gts/common/error.h"

namespace gts {

namespace {

bool valid(const cv::Vec3f& p) {
  return std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]) && p[2] > 0;
}

// The dominant plane by PCL's RANSAC on an even subsample (RANSAC needs no more than a few tens
// of thousands of points to find a floor, and the full cloud would only cost time).
Eigen::Vector4d dominantPlane(const cv::Mat& xyz, const std::string& name) {
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  const int stride = xyz.total() > 80000 ? 2 : 1;
  for (int y = 0; y < xyz.rows; y += stride)
    for (int x = 0; x < xyz.cols; x += stride) {
      const cv::Vec3f& p = xyz.at<cv::Vec3f>(y, x);
      if (valid(p)) cloud->push_back(pcl::PointXYZ(p[0], p[1], p[2]));
    }
  if (cloud->size() < 1000)
    throw Error(name + ": only " + std::to_string(cloud->size()) +
                " points with depth, too few to measure the sensor");
  pcl::SACSegmentation<pcl::PointXYZ> seg;
  seg.setModelType(pcl::SACMODEL_PLANE);
  seg.setMethodType(pcl::SAC_RANSAC);
  // Wide enough for a Kinect's noise at 2 m (about 8 mm RMS); the bins refit tighter.
  seg.setDistanceThreshold(0.02);
  seg.setMaxIterations(1000);
  seg.setOptimizeCoefficients(true);
  seg.setInputCloud(cloud);
  pcl::PointIndices inliers;
  pcl::ModelCoefficients coefficients;
  seg.segment(inliers, coefficients);
  if (inliers.indices.size() < 1000 / static_cast<std::size_t>(stride * stride) ||
      coefficients.values.size() != 4)
    throw Error(name + ": no plane (floor or table) of at least 1000 points to measure on");
  Eigen::Vector4d plane(coefficients.values[0], coefficients.values[1], coefficients.values[2],
                        coefficients.values[3]);
  plane /= plane.head<3>().norm();
  if (plane[3] < 0) plane = -plane;  // the camera (origin) on the positive side
  return plane;
}

// Depth residual of p along its viewing ray: observed z minus the z where the ray meets the
// plane. Sensor noise is axial, so this is the quantity a sensor model's sigma(z) describes.
double depthResidual(const Eigen::Vector3d& p, const Eigen::Vector4d& plane) {
  const double along = plane.head<3>().dot(p);
  if (std::fabs(along) < 1e-9) return 1e9;
  const double t = -plane[3] / along;  // the ray point t * p lies on the plane
  return p.z() - t * p.z();
}

// Least-squares plane through points (centroid + smallest eigenvector).
Eigen::Vector4d fitPlane(const std::vector<Eigen::Vector3d>& pts, const Eigen::Vector4d& guess) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : pts)
    c += p;
  c /= double(pts.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const Eigen::Vector3d& p : pts)
    cov += (p - c) * (p - c).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov);
  Eigen::Vector3d n = es.eigenvectors().col(0);
  if (n.dot(guess.head<3>()) < 0) n = -n;
  return Eigen::Vector4d(n.x(), n.y(), n.z(), -n.dot(c));
}

double distance(const Eigen::Vector3d& p, const Eigen::Vector4d& plane) {
  return plane.head<3>().dot(p) + plane[3];
}

// One bin's residual statistics: its points are refitted with a plane of their own (a strip
// of floor is flat but a cloud's global plane may be slightly bent by lens distortion), then
// points farther than trimSigmas RMS (objects standing on the plane, flying pixels) are
// dropped, a few rounds.
DepthBinStats binStats(std::vector<Eigen::Vector3d> pts, Eigen::Vector4d plane,
                       const SensorStatsOptions& o) {
  DepthBinStats s;
  double limit = o.planeBand;
  for (int round = 0; round < 6 && pts.size() >= 3; ++round) {
    plane = fitPlane(pts, plane);
    double ss = 0;
    for (const Eigen::Vector3d& p : pts)
      ss += std::pow(distance(p, plane), 2);
    const double rms = std::sqrt(ss / double(pts.size()));
    limit = std::min(limit, o.trimSigmas * rms);
    std::vector<Eigen::Vector3d> kept;
    kept.reserve(pts.size());
    for (const Eigen::Vector3d& p : pts)
      if (std::fabs(distance(p, plane)) <= limit) kept.push_back(p);
    const bool stable = kept.size() == pts.size();
    pts.swap(kept);
    if (stable) break;
  }
  s.points = long(pts.size());
  for (const Eigen::Vector3d& p : pts) {
    s.sumSquares += std::pow(distance(p, plane), 2);
    s.sumSquaresAlongRay += std::pow(depthResidual(p, plane), 2);
  }
  return s;
}

MissingDepthStats missingDepth(const cv::Mat& xyz) {
  MissingDepthStats m;
  cv::Mat missing(xyz.rows, xyz.cols, CV_8U);
  for (int y = 0; y < xyz.rows; ++y)
    for (int x = 0; x < xyz.cols; ++x)
      missing.at<uchar>(y, x) = valid(xyz.at<cv::Vec3f>(y, x)) ? 0 : 255;
  m.pixels = long(xyz.total());
  m.missing = cv::countNonZero(missing);
  if (m.missing == 0) return m;
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(missing, labels, stats, centroids, 8, CV_32S);
  m.components = n - 1;
  // Nearest and farthest valid depth around each region.
  std::vector<float> nearZ(n, 1e30f), farZ(n, 0.f);
  for (int y = 0; y < xyz.rows; ++y)
    for (int x = 0; x < xyz.cols; ++x) {
      const int l = labels.at<int>(y, x);
      if (l == 0) continue;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int yy = y + dy, xx = x + dx;
          if (yy < 0 || xx < 0 || yy >= xyz.rows || xx >= xyz.cols) continue;
          if (labels.at<int>(yy, xx) != 0) continue;
          const float z = xyz.at<cv::Vec3f>(yy, xx)[2];
          nearZ[l] = std::min(nearZ[l], z);
          farZ[l] = std::max(farZ[l], z);
        }
    }
  for (int y = 0; y < xyz.rows; ++y) {
    int lastValid = -1;
    for (int x = 0; x < xyz.cols; ++x) {
      if (!valid(xyz.at<cv::Vec3f>(y, x))) continue;
      if (lastValid >= 0 && x - lastValid > 1) {
        const float zl = xyz.at<cv::Vec3f>(y, lastValid)[2], zr = xyz.at<cv::Vec3f>(y, x)[2];
        if (std::max(zl, zr) > 1.05f * std::min(zl, zr))
          (zr < zl ? m.gapsLeftOfNearer : m.gapsRightOfNearer) += x - lastValid - 1;
      }
      lastValid = x;
    }
  }
  const long large = std::max<long>(10, m.pixels / 100);
  for (int l = 1; l < n; ++l) {
    const long area = stats.at<int>(l, cv::CC_STAT_AREA);
    if (area <= 2) m.inSpecks += area;
    if (area >= 10) m.inClusters += area;
    if (farZ[l] == 0.f || area >= large)
      m.outOfRange += area;
    else if (farZ[l] > 1.05f * nearZ[l])
      m.atDepthEdges += area;
  }
  return m;
}

}  // namespace

SensorStats measureSensor(const cv::Mat& xyz, const std::string& name,
                          const SensorStatsOptions& o) {
  if (xyz.type() != CV_32FC3 || xyz.rows < 2 || xyz.cols < 2)
    throw Error(name + ": not an organized XYZ cloud");
  SensorStats s;
  s.missing = missingDepth(xyz);
  s.plane = dominantPlane(xyz, name);

  std::vector<std::vector<Eigen::Vector3d>> perBin;
  std::set<float> near1m;
  for (int y = 0; y < xyz.rows; ++y)
    for (int x = 0; x < xyz.cols; ++x) {
      const cv::Vec3f& v = xyz.at<cv::Vec3f>(y, x);
      if (!valid(v)) continue;
      if (v[2] >= 0.95f && v[2] <= 1.05f) near1m.insert(v[2]);
      const Eigen::Vector3d p(v[0], v[1], v[2]);
      if (std::fabs(distance(p, s.plane)) > o.planeBand) continue;
      ++s.planePoints;
      const std::size_t bin = static_cast<std::size_t>(p.z() / o.binWidth);
      if (bin >= 200) continue;  // beyond 20 m: not a sensor we model
      if (perBin.size() <= bin) perBin.resize(bin + 1);
      perBin[bin].push_back(p);
    }
  s.bins.resize(perBin.size());
  for (std::size_t b = 0; b < perBin.size(); ++b) {
    if (long(perBin[b].size()) >= o.minPointsPerBin) s.bins[b] = binStats(perBin[b], s.plane, o);
    s.bins[b].zMin = double(b) * o.binWidth;
    s.bins[b].zMax = double(b + 1) * o.binWidth;
    if (s.bins[b].points < o.minPointsPerBin) s.bins[b] = {s.bins[b].zMin, s.bins[b].zMax};
  }
  s.distinctDepthsNear1m = long(near1m.size());
  // A handful of distinct values is a quantized sensor; thousands are a continuous one (or
  // noise added after quantization), whose "step" says nothing.
  if (near1m.size() >= 5)
    s.depthStepNear1m = double(*near1m.rbegin() - *near1m.begin()) / double(near1m.size() - 1);
  return s;
}

SensorStats poolSensorStats(const std::vector<SensorStats>& all) {
  SensorStats p;
  double steps = 0;
  int withStep = 0;
  for (const SensorStats& s : all) {
    if (p.bins.size() < s.bins.size()) p.bins.resize(s.bins.size());
    for (std::size_t b = 0; b < s.bins.size(); ++b) {
      p.bins[b].zMin = s.bins[b].zMin;
      p.bins[b].zMax = s.bins[b].zMax;
      p.bins[b].points += s.bins[b].points;
      p.bins[b].sumSquares += s.bins[b].sumSquares;
      p.bins[b].sumSquaresAlongRay += s.bins[b].sumSquaresAlongRay;
    }
    p.planePoints += s.planePoints;
    if (s.depthStepNear1m) steps += *s.depthStepNear1m, ++withStep;
    p.distinctDepthsNear1m += s.distinctDepthsNear1m;
    p.missing.pixels += s.missing.pixels;
    p.missing.missing += s.missing.missing;
    p.missing.components += s.missing.components;
    p.missing.inSpecks += s.missing.inSpecks;
    p.missing.inClusters += s.missing.inClusters;
    p.missing.atDepthEdges += s.missing.atDepthEdges;
    p.missing.outOfRange += s.missing.outOfRange;
    p.missing.gapsLeftOfNearer += s.missing.gapsLeftOfNearer;
    p.missing.gapsRightOfNearer += s.missing.gapsRightOfNearer;
  }
  if (withStep > 0) p.depthStepNear1m = steps / withStep;
  return p;
}

}  // namespace gts
