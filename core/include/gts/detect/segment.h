#pragma once
// Tabletop segmentation, the detector's first stage (section IV of the paper): the supporting
// plane by RANSAC (normal along the gravity vector when it is known, PCL's perpendicular-plane
// model), the highest plane with enough support; the points above it clustered (PCL's Euclidean
// clustering); clusters kept only when they stand on the supporting region, near enough to be an
// object on it, and object-sized; parts that float above another cluster's footprint join it.
// Each cluster becomes an image mask.
#include <Eigen/Geometry>
#include <optional>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "gts/common/progress.h"
#include "gts/dataset/camera.h"

namespace gts::detect {

// What the detector sees of one view: no ground truth.
struct DetectionView {
  cv::Mat color;  // BGR8
  cv::Mat cloud;  // CV_32FC3 camera frame, NaN = no measurement
  CameraIntrinsics camera;
  std::optional<Eigen::Vector3d> gravity;  // unit, camera frame ("down"), when known
};

struct SegmentParams {
  double planeThreshold = 0.012;    // RANSAC inlier distance, metres
  double gravityEpsDeg = 15.0;      // plane normal within this of the gravity vector
  int maxPlanes = 4;                // planes tried, highest supported one kept
  int planeSamplePoints = 8000;     // the planes are searched on an even sample of this size
  double minPlaneShare = 0.05;      // a plane needs this share of the valid points
  double minSupportOfBest = 0.5;    // the table: the highest plane with this share of the best's
  double minHeight = 0.008;         // above the plane, metres (its noise stays below)
  double maxHeight = 0.45;          // objects on a table are shorter than this
  double clusterTolerance = 0.012;  // Euclidean clustering distance, metres
  double clusterVoxel = 0.004;      // clustered on one point per voxel of this side, metres
  // Smaller clusters are dropped. An object mostly hidden shows a few hundred pixels (16 of
  // the 55 objects at least partly visible that no cluster held in a quarter of the default
  // dataset had 150-300), but at 200 the clusters of objects the models do not know gave
  // bench_detect more wrong declarations than it allows (7 of 27 with 10 objects).
  int minClusterPoints = 300;
  // Largest side of a cluster's box, metres. Two large boxes side by side near the camera make
  // one cluster wider than 45 cm (the default dataset's scene 13, view 2); with 60 cm the first
  // dataset's run found 4 more objects and no more false ones.
  double maxClusterExtent = 0.6;
  // Clusters whose centre is farther from the camera are the room's clutter (a Kinect's depth
  // there is too coarse to recognise a tabletop object anyway; the real milk scene's chairs
  // stand 1.65 m away, the generator's objects at most 1.55 m).
  double maxDistance = 1.6;
  // A cluster whose lowest point is higher than this above the plane does not stand on it: it
  // is part of the object under it (a bottle's handle beyond the clustering distance) and joins
  // the cluster whose footprint it overlaps; over none, it is an object whose foot is hidden
  // (the top of a box behind a nearer one) and stays a cluster of its own.
  double maxFloat = 0.03;
  double supportMargin = 0.03;  // how far outside the plane's inliers a footprint may lie
};

struct Cluster {
  std::vector<int> pixels;  // row-major pixel indices into the view
  cv::Mat mask;             // CV_8U, 255 on the cluster's pixels
  Eigen::Vector3f centroid = Eigen::Vector3f::Zero();
  Eigen::Vector3f extent = Eigen::Vector3f::Zero();  // box sides in the plane frame
  float height = 0;                                  // top above the plane
  Eigen::Vector4d plane = Eigen::Vector4d::Zero();   // the plane it stands on (Segmentation's)
};

struct Segmentation {
  bool hasPlane = false;
  Eigen::Vector4d plane = Eigen::Vector4d::Zero();  // n.p + d = 0, n pointing up (to the camera)
  int planeInliers = 0;
  std::vector<Cluster> clusters;
  int droppedClusters = 0;  // found but not on the support, too far, too big or too small
};

// The cluster of `view` made of `pixels` (row-major indices of pixels with depth): its centroid,
// its box in the frame of `plane` and its height above it, and its mask (pixels without depth
// inside its outline included).
Cluster makeCluster(const DetectionView& view, const Eigen::Vector4d& plane,
                    std::vector<int> pixels);

// Never throws on a view without a plane or clusters: it then has none. Throws gts::Cancelled
// between its steps once `cancel` is cancelled.
Segmentation segmentTabletop(const DetectionView& view, const SegmentParams& params = {},
                             const ProgressSink* cancel = nullptr);

}  // namespace gts::detect
