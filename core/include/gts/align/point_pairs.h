#pragma once
// Rough placement of a model from point pairs the user picks: a point on the model and the
// point of the observed cloud it belongs on, at least three pairs.
#include <vector>

#include <Eigen/Geometry>

namespace gts {

struct PointPairFit {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  // model -> camera, metres
  double rmsError = 0;                                     // metres, over all pairs
  std::vector<double> pairErrors;  // |pose * model[i] - scene[i]| in metres, per pair
};

// The rigid transform (rotation and translation, no scale) minimising the squared distances
// between pose * modelPoints[i] and scenePoints[i] (Umeyama / Kabsch; never a reflection).
// Throws gts::Error for fewer than 3 pairs, different counts, non-finite points, or points that
// are all (nearly) coincident or collinear on either side, where the rotation about the line is
// not determined.
PointPairFit fitPoseFromPointPairs(const std::vector<Eigen::Vector3d>& modelPoints,
                                   const std::vector<Eigen::Vector3d>& scenePoints);

}  // namespace gts
