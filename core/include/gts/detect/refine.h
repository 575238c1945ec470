#pragma once
// Pose refinement of a declared detection. RANSAC's pose rests on descriptor matches, each a
// few millimetres from its true partner (the model keeps one feature per 5 mm voxel), so it is
// good to a few degrees, which 70 cm from the camera moves the model's origin by centimetres.
// The declared candidate's pose is refined by ICP (PCL's) of the cluster's points onto the
// object's model cloud: partial view onto full model, so every test point has a model point
// to pair with; pairs farther than maxDistance (a neighbour merged into the cluster, the
// floor) are left out. Only the declared candidate is refined: refining every candidate cost
// four times the detector's time per view and changed no decision.
#include <Eigen/Geometry>
#include <memory>
#include <vector>

#include "gts/common/progress.h"
#include "gts/detect/models.h"

namespace gts::detect {

struct RefineParams {
  double maxDistance = 0.01;  // metres: pairs farther apart are not the same surface
  int iterations = 20;        // 0 = no refinement
  int maxPoints = 1000;       // cluster points used (an even subsample)
};

// The model clouds of all objects with their kd-trees, built once per model set.
class RefineIndex {
 public:
  explicit RefineIndex(const ModelSet& models);
  ~RefineIndex();
  RefineIndex(const RefineIndex&) = delete;
  RefineIndex& operator=(const RefineIndex&) = delete;

  // `pose` (model -> camera) refined on `points` (camera frame); `pose` itself when ICP does
  // not converge or there is too little to align. Checks `cancel` between rounds of ICP
  // iterations. Thread-safe.
  Eigen::Isometry3d refine(int object, const Eigen::Isometry3d& pose,
                           const std::vector<Eigen::Vector3f>& points, const RefineParams& params,
                           const ProgressSink* cancel = nullptr) const;
  // `pose` moved along the plane with unit normal `normal` (camera frame) and turned about it
  // (three of its six degrees of freedom) to bring the object's model cloud onto `points` by
  // ICP: each point paired with its nearest model point within maxDistance, the motion in the
  // plane fitted to the pairs in closed form, params.iterations times. What stands on a table
  // stays on it, which a free ICP from a rough start does not keep. Thread-safe.
  Eigen::Isometry3d alignOnPlane(int object, const Eigen::Isometry3d& pose,
                                 const std::vector<Eigen::Vector3f>& points,
                                 const Eigen::Vector3d& normal, const RefineParams& params) const;
  // For each of `points` (camera frame), whether it lies within `radius` of the object's model
  // cloud placed at `pose`: what a detection of the object explains of a cluster. Thread-safe.
  std::vector<char> nearModel(int object, const Eigen::Isometry3d& pose,
                              const std::vector<Eigen::Vector3f>& points, double radius) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace gts::detect
