#pragma once
// The two pieces of PCL's ICP that the snap replaces (private to the align module):
// - GridCorrespondences: nearest model sample within the correspondence distance, answered by
//   a NearestGrid (see nearest_grid.h for why not PCL's kd-tree);
// - DampedPointToPlane: PCL's linear least-squares point-to-plane step with weak point-to-point
//   rows and a little Tikhonov damping. Undamped, a direction the observed points do not
//   constrain (a can turns freely about its axis) is solved from noise and the model jumps or
//   drifts; damped, such a direction does not move. The point-to-point rows give the otherwise
//   free slide of a box along a visible edge a pull from the observed face's ends.
#include <pcl/point_types.h>
#include <pcl/registration/correspondence_estimation.h>
#include <pcl/registration/transformation_estimation_point_to_plane_lls.h>

#include <memory>

#include "nearest_grid.h"

namespace gts::align {

class GridCorrespondences
    : public pcl::registration::CorrespondenceEstimationBase<pcl::PointNormal, pcl::PointNormal,
                                                             float> {
 public:
  explicit GridCorrespondences(std::shared_ptr<const NearestGrid> grid);
  // Correspondence::distance is squared, as PCL's own estimator sets it.
  void determineCorrespondences(pcl::Correspondences& out, double maxDistance) override;
  // ICP here is one-directional; this is the same as determineCorrespondences.
  void determineReciprocalCorrespondences(pcl::Correspondences& out, double maxDistance) override;
  Ptr clone() const override;

 private:
  std::shared_ptr<const NearestGrid> grid_;
};

class DampedPointToPlane
    : public pcl::registration::TransformationEstimationPointToPlaneLLS<pcl::PointNormal,
                                                                        pcl::PointNormal, float> {
 public:
  using pcl::registration::TransformationEstimationPointToPlaneLLS<
      pcl::PointNormal, pcl::PointNormal, float>::estimateRigidTransformation;
  // The step moving source points onto the target's tangent planes (the target must carry
  // normals). Coordinates should be centred on the object, as the snap's work frame is.
  void estimateRigidTransformation(const pcl::PointCloud<pcl::PointNormal>& source,
                                   const pcl::PointCloud<pcl::PointNormal>& target,
                                   const pcl::Correspondences& correspondences,
                                   Matrix4& transform) const override;
};

}  // namespace gts::align
