#pragma once
// Objects standing together: touching objects (a bottle against a box, a cup in front of a
// can) make one cluster, and the paper's detector declares at most one object per cluster, so
// the others are missed. Once an object is declared in a cluster, the rest of the cluster -
// the points its posed model does not explain - is detected again as a cluster of its own.
#include <Eigen/Geometry>
#include <vector>

#include "gts/detect/refine.h"
#include "gts/detect/segment.h"

namespace gts::detect {

struct SplitParams {
  // Objects declared per segmented cluster, counting the first; 1 = one (the paper).
  int maxObjects = 3;
  // Cluster points within this of the declared model are the declared object's: a Kinect's
  // depth noise at 1.5 m (up to 8 mm) plus the refined pose's error.
  double radius = 0.015;
  // A rest smaller than this (points with depth) is the rim of the declared object or a glimpse
  // of something the detector could not tell anyway.
  int minPoints = 300;
};

// What a detection of model `object` at `pose` leaves of `cluster`: its points farther than
// params.radius from the posed model, in the parts they make in the image (8-connected once an
// opening has cut the thin rims along the declared object's outline), each of at least
// params.minPoints pixels with depth, largest first.
std::vector<Cluster> restOfCluster(const DetectionView& view, const Eigen::Vector4d& plane,
                                   const Cluster& cluster, const RefineIndex& models, int object,
                                   const Eigen::Isometry3d& pose, const SplitParams& params);

}  // namespace gts::detect
