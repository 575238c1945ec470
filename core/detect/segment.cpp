#include "gts/detect/segment.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>

#include <pcl/ModelCoefficients.h>
#include <pcl/console/print.h>
#include <pcl/point_types.h>
#include <pcl/sample_consensus/method_types.h>
#include <pcl/sample_consensus/model_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/sac_segmentation.h>
#include <opencv2/imgproc.hpp>

namespace gts::detect {

namespace {

using Cloud = pcl::PointCloud<pcl::PointXYZ>;

bool isValid(const cv::Vec3f& p) {
  return std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]) && p[2] > 0;
}

struct Plane {
  Eigen::Vector4d coeff;  // unit normal pointing up / towards the camera
  int support = 0;        // inliers among the RANSAC sample
};

void checkCancel(const ProgressSink* cancel) {
  if (cancel) cancel->throwIfCancelled();
}

// Planes by RANSAC, one after another on what the previous ones left.
std::vector<Plane> findPlanes(const Cloud::Ptr& sample, const DetectionView& view,
                              const SegmentParams& p, const ProgressSink* cancel) {
  std::vector<Plane> planes;
  Cloud::Ptr rest(new Cloud(*sample));
  const std::size_t minSupport =
      std::max<std::size_t>(200, std::size_t(p.minPlaneShare * double(sample->size())));
  for (int k = 0; k < p.maxPlanes && rest->size() >= minSupport; ++k) {
    checkCancel(cancel);
    pcl::SACSegmentation<pcl::PointXYZ> seg;
    seg.setOptimizeCoefficients(true);
    seg.setMethodType(pcl::SAC_RANSAC);
    seg.setDistanceThreshold(p.planeThreshold);
    seg.setMaxIterations(500);
    if (view.gravity) {
      seg.setModelType(pcl::SACMODEL_PERPENDICULAR_PLANE);
      seg.setAxis(view.gravity->cast<float>());
      seg.setEpsAngle(p.gravityEpsDeg * M_PI / 180.0);
    } else {
      seg.setModelType(pcl::SACMODEL_PLANE);
    }
    seg.setInputCloud(rest);
    pcl::PointIndices inliers;
    pcl::ModelCoefficients c;
    seg.segment(inliers, c);
    if (inliers.indices.size() < minSupport || c.values.size() != 4) break;
    Eigen::Vector4d coeff(c.values[0], c.values[1], c.values[2], c.values[3]);
    coeff /= coeff.head<3>().norm();
    // Up: against gravity when known, else towards the camera (the origin).
    const bool flip = view.gravity ? coeff.head<3>().dot(*view.gravity) > 0 : coeff[3] < 0;
    if (flip) coeff = -coeff;
    planes.push_back({coeff, int(inliers.indices.size())});
    std::vector<bool> in(rest->size(), false);
    for (int i : inliers.indices)
      in[std::size_t(i)] = true;
    Cloud::Ptr next(new Cloud);
    for (std::size_t i = 0; i < rest->size(); ++i)
      if (!in[i]) next->push_back((*rest)[i]);
    rest = next;
  }
  return planes;
}

// Euclidean clustering on one point per cubic voxel of clusterVoxel metres, each point then
// joining its voxel's cluster. On every point it took 0.65 s per view (a radius search per
// point, each finding hundreds of neighbours within the tolerance at tabletop range); on the
// voxels a tenth of that. The region growing is PCL's extractEuclideanClusters written out on
// PCL's kd-tree only so that it can check for a Cancel as it goes: PCL's call cannot be
// interrupted and took up to 0.13 s, 0.25 s on a loaded machine. Clusters of fewer than
// minClusterPoints points are dropped.
std::vector<pcl::PointIndices> euclideanClusters(const Cloud& points, const SegmentParams& p,
                                                 const ProgressSink* cancel) {
  struct KeyHash {
    std::size_t operator()(const Eigen::Vector3i& k) const {
      return std::size_t(k.x()) * 73856093u ^ std::size_t(k.y()) * 19349663u ^
             std::size_t(k.z()) * 83492791u;
    }
  };
  std::unordered_map<Eigen::Vector3i, int, KeyHash> voxelIndex;
  Cloud::Ptr voxels(new Cloud);
  std::vector<int> voxelOf(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3f q = points[i].getVector3fMap();
    const Eigen::Vector3i key = (q / float(p.clusterVoxel)).array().floor().cast<int>();
    const auto [it, added] = voxelIndex.emplace(key, int(voxels->size()));
    if (added) voxels->push_back(points[i]);
    voxelOf[i] = it->second;
  }
  pcl::search::KdTree<pcl::PointXYZ> tree(false);
  tree.setInputCloud(voxels);
  std::vector<int> label(voxels->size(), -1);
  std::vector<int> queue, found;
  std::vector<float> dist;
  int nClusters = 0, visited = 0;
  for (std::size_t seed = 0; seed < voxels->size(); ++seed) {
    if (label[seed] >= 0) continue;
    queue.assign(1, int(seed));
    label[seed] = nClusters;
    for (std::size_t q = 0; q < queue.size(); ++q) {
      if (++visited % 2048 == 0) checkCancel(cancel);
      tree.radiusSearch((*voxels)[std::size_t(queue[q])], p.clusterTolerance, found, dist);
      for (int j : found)
        if (label[std::size_t(j)] < 0) {
          label[std::size_t(j)] = nClusters;
          queue.push_back(j);
        }
    }
    ++nClusters;
  }
  std::vector<pcl::PointIndices> clusters(static_cast<std::size_t>(nClusters));
  for (std::size_t i = 0; i < points.size(); ++i)
    if (label[std::size_t(voxelOf[i])] >= 0)
      clusters[std::size_t(label[std::size_t(voxelOf[i])])].indices.push_back(int(i));
  clusters.erase(std::remove_if(clusters.begin(), clusters.end(),
                                [&](const pcl::PointIndices& c) {
                                  return int(c.indices.size()) < p.minClusterPoints;
                                }),
                 clusters.end());
  return clusters;
}

// An orthonormal basis (u, v) of the plane.
void planeBasis(const Eigen::Vector3d& n, Eigen::Vector3d& u, Eigen::Vector3d& v) {
  u = n.unitOrthogonal();
  v = n.cross(u);
}

}  // namespace

Cluster makeCluster(const DetectionView& view, const Eigen::Vector4d& plane,
                    std::vector<int> pixels) {
  const cv::Mat& xyz = view.cloud;
  const Eigen::Vector3d n = plane.head<3>();
  Eigen::Vector3d u, v;
  planeBasis(n, u, v);
  Cluster c;
  c.plane = plane;
  c.pixels = std::move(pixels);
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e9), hi = Eigen::Vector3d::Constant(-1e9);
  for (int px : c.pixels) {
    const cv::Vec3f& q = xyz.at<cv::Vec3f>(px / xyz.cols, px % xyz.cols);
    const Eigen::Vector3d pt(q[0], q[1], q[2]);
    sum += pt;
    const Eigen::Vector3d local(u.dot(pt), v.dot(pt), n.dot(pt) + plane[3]);
    lo = lo.cwiseMin(local);
    hi = hi.cwiseMax(local);
  }
  if (c.pixels.empty()) lo = hi = Eigen::Vector3d::Zero();
  c.centroid = (sum / double(std::max<std::size_t>(1, c.pixels.size()))).cast<float>();
  c.extent = (hi - lo).cast<float>();
  c.height = float(hi.z());
  c.mask = cv::Mat::zeros(xyz.rows, xyz.cols, CV_8U);
  for (int px : c.pixels)
    c.mask.data[px] = 255;
  // Pixels without depth inside the cluster's outline belong to it too.
  cv::morphologyEx(c.mask, c.mask, cv::MORPH_CLOSE,
                   cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(5, 5)));
  return c;
}

Segmentation segmentTabletop(const DetectionView& view, const SegmentParams& p,
                             const ProgressSink* cancel) {
  // PCL's RANSAC reports every degenerate sample and every view without a plane on stderr: in
  // a run over hundreds of views that buries the progress and the real errors, and a view
  // without a table is an answer here (no clusters), not an error.
  static const bool quiet = [] {
    pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
    return true;
  }();
  (void)quiet;
  Segmentation s;
  const cv::Mat& xyz = view.cloud;
  if (xyz.empty() || xyz.type() != CV_32FC3) return s;
  // Planes are searched on an even sample of at most planeSamplePoints: a RANSAC iteration
  // scans every point, and on a view without a second good plane all 500 run (0.65 s on
  // 20 000 points, longer than a Cancel may wait); the plane found is then applied to every
  // pixel below.
  int valid = 0;
  for (int y = 0; y < xyz.rows; ++y)
    for (int x = 0; x < xyz.cols; ++x)
      valid += isValid(xyz.at<cv::Vec3f>(y, x));
  const int stride =
      std::max(1, int(std::ceil(std::sqrt(double(valid) / double(p.planeSamplePoints)))));
  Cloud::Ptr sample(new Cloud);
  for (int y = 0; y < xyz.rows; y += stride)
    for (int x = 0; x < xyz.cols; x += stride) {
      const cv::Vec3f& q = xyz.at<cv::Vec3f>(y, x);
      if (isValid(q)) sample->push_back(pcl::PointXYZ(q[0], q[1], q[2]));
    }
  if (sample->size() < 300) return s;
  const std::vector<Plane> planes = findPlanes(sample, view, p, cancel);
  if (planes.empty()) return s;
  // With gravity the highest well-supported plane is the table (a floor lies below it, the tops
  // of boxes standing on it above it with a fraction of its support); without, the best
  // supported one.
  const Plane* best = &planes.front();
  if (view.gravity) {
    int most = 0;
    for (const Plane& pl : planes)
      most = std::max(most, pl.support);
    for (const Plane& pl : planes)
      if (pl.support >= p.minSupportOfBest * most && -pl.coeff[3] > -best->coeff[3]) best = &pl;
  }
  s.hasPlane = true;
  s.plane = best->coeff;
  const Eigen::Vector3d n = s.plane.head<3>();
  Eigen::Vector3d u, v;
  planeBasis(n, u, v);

  // The support region: the plane's inliers in plane coordinates, as a convex hull.
  std::vector<cv::Point2f> support;
  Cloud::Ptr above(new Cloud);
  std::vector<int> abovePixel;
  for (int y = 0; y < xyz.rows; ++y)
    for (int x = 0; x < xyz.cols; ++x) {
      const cv::Vec3f& q = xyz.at<cv::Vec3f>(y, x);
      if (!isValid(q)) continue;
      const Eigen::Vector3d pt(q[0], q[1], q[2]);
      const double h = n.dot(pt) + s.plane[3];
      if (std::fabs(h) < p.planeThreshold) {
        ++s.planeInliers;
        if ((x + y) % 4 == 0) support.emplace_back(float(u.dot(pt)), float(v.dot(pt)));
      } else if (h > p.minHeight && h < p.maxHeight && pt.norm() < p.maxDistance + 0.5) {
        above->push_back(pcl::PointXYZ(q[0], q[1], q[2]));
        abovePixel.push_back(y * xyz.cols + x);
      }
    }
  std::vector<cv::Point2f> hull;
  if (support.size() >= 3) cv::convexHull(support, hull);
  if (above->size() < std::size_t(p.minClusterPoints) || hull.size() < 3) return s;

  checkCancel(cancel);
  const std::vector<pcl::PointIndices> found = euclideanClusters(*above, p, cancel);
  checkCancel(cancel);

  struct Part {
    std::vector<int> points;  // indices into `above`
    Eigen::Vector3d lo, hi;   // box in plane coordinates (u, v, height)
    bool alive = true;
  };
  std::vector<Part> parts;
  for (const pcl::PointIndices& idx : found) {
    Part part{idx.indices, Eigen::Vector3d::Constant(1e9), Eigen::Vector3d::Constant(-1e9)};
    for (int i : idx.indices) {
      const pcl::PointXYZ& q = (*above)[std::size_t(i)];
      const Eigen::Vector3d pt(q.x, q.y, q.z);
      const Eigen::Vector3d local(u.dot(pt), v.dot(pt), n.dot(pt) + s.plane[3]);
      part.lo = part.lo.cwiseMin(local);
      part.hi = part.hi.cwiseMax(local);
    }
    parts.push_back(std::move(part));
  }
  // Floating parts join the standing part whose footprint they overlap most.
  auto overlap = [](const Part& a, const Part& b) {
    const double w = std::min(a.hi.x(), b.hi.x()) - std::max(a.lo.x(), b.lo.x());
    const double h = std::min(a.hi.y(), b.hi.y()) - std::max(a.lo.y(), b.lo.y());
    return w > 0 && h > 0 ? w * h : 0.0;
  };
  for (Part& f : parts) {
    if (f.lo.z() <= p.maxFloat) continue;
    Part* host = nullptr;
    double best = 0;
    for (Part& g : parts)
      if (&g != &f && g.alive && g.lo.z() <= p.maxFloat && overlap(f, g) > best)
        best = overlap(f, g), host = &g;
    // Over no standing part's footprint it is an object of its own whose foot is hidden (behind
    // a nearer object, below the image's edge): it stays a cluster.
    if (!host) continue;
    f.alive = false;
    host->points.insert(host->points.end(), f.points.begin(), f.points.end());
    host->lo = host->lo.cwiseMin(f.lo);
    host->hi = host->hi.cwiseMax(f.hi);
  }

  for (const Part& part : parts) {
    if (!part.alive) continue;
    // Where the cluster stands: its footprint's centre, which must lie on the support (a
    // cluster beside the table does not).
    const cv::Point2f foot(float(0.5 * (part.lo.x() + part.hi.x())),
                           float(0.5 * (part.lo.y() + part.hi.y())));
    const bool onSupport = cv::pointPolygonTest(hull, foot, true) > -p.supportMargin;
    const double extent = (part.hi - part.lo).maxCoeff();
    if (!onSupport || extent > p.maxClusterExtent) {
      ++s.droppedClusters;
      continue;
    }
    std::vector<int> pixels;
    pixels.reserve(part.points.size());
    for (int i : part.points)
      pixels.push_back(abovePixel[std::size_t(i)]);
    Cluster c = makeCluster(view, s.plane, std::move(pixels));
    if (c.centroid.norm() > p.maxDistance) {
      ++s.droppedClusters;
      continue;
    }
    s.clusters.push_back(std::move(c));
  }
  return s;
}

}  // namespace gts::detect
