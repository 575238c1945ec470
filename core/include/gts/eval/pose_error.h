#pragma once
// Pose errors of an estimated pose against the ground truth, as the BOP toolkit defines them
// (bop_toolkit_lib/pose_error.py, misc.py): translation and rotation error, ADD and ADD-S
// (Hinterstoisser et al.), and the BOP challenge's MSSD and MSPD, which take the object's
// symmetries into account. Poses map model to camera; lengths are metres (BOP files hold
// millimetres: convert on reading), MSPD is in pixels, angles in degrees. `points` are the model's
// vertices in its own frame.
#include <Eigen/Geometry>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "gts/dataset/camera.h"
#include "gts/dataset/types.h"

namespace gts {

// Every transformation that leaves the model looking the same: the identity, the discrete ones
// (models_info "symmetries_discrete", as model-frame isometries), and each continuous symmetry
// discretised so that the vertex farthest from its axis travels at most `maxStep` (a fraction
// of the diameter) between neighbouring rotations - ceil(pi / maxStep) rotations, the toolkit's
// rule - combined with each discrete one. BOP evaluates with maxStep 0.01.
std::vector<Eigen::Isometry3d> symmetryTransformations(
    const std::vector<Eigen::Isometry3d>& discrete,
    const std::vector<ContinuousSymmetry>& continuous, double maxStep = 0.01);

// |t_est - t_gt|.
double translationError(const Eigen::Isometry3d& est, const Eigen::Isometry3d& gt);
// The angle of R_est R_gt^T, in degrees (0-180).
double rotationErrorDeg(const Eigen::Isometry3d& est, const Eigen::Isometry3d& gt);
// ADD: the mean distance between each model point under the two poses.
double addError(const Eigen::Isometry3d& est, const Eigen::Isometry3d& gt,
                const std::vector<Eigen::Vector3d>& points);
// ADD-S: the mean, over the model points under the true pose, of the distance to the nearest
// model point under the estimated pose (for symmetric objects).
double addsError(const Eigen::Isometry3d& est, const Eigen::Isometry3d& gt,
                 const std::vector<Eigen::Vector3d>& points);
// MSSD: over the symmetries S of the model (symmetryTransformations, the identity included), the
// smallest maximum distance between the model points under est and under gt * S.
double mssdError(const Eigen::Isometry3d& est, const Eigen::Isometry3d& gt,
                 const std::vector<Eigen::Vector3d>& points,
                 const std::vector<Eigen::Isometry3d>& symmetries);
// MSPD: as MSSD, with the distance between the points' projections by `camera`, in pixels.
double mspdError(const Eigen::Isometry3d& est, const Eigen::Isometry3d& gt,
                 const CameraIntrinsics& camera, const std::vector<Eigen::Vector3d>& points,
                 const std::vector<Eigen::Isometry3d>& symmetries);

// VSD, the Visible Surface Discrepancy (BOP's "step" cost, "bop19" visibility): from the test
// depth and the model rendered at the estimated and the true pose (CV_32F z in metres, 0 = none,
// all of one size), per misalignment tolerance tau (metres), the share of the union of the two
// visible surfaces where they are not both visible or their distances from the camera differ by
// tau or more. A pixel of the model is visible when it lies no more than `delta` behind the test
// surface, or where the test has no depth; the estimate is also visible wherever the truth is
// and it covers. 1 for every tau when neither is visible.
std::vector<double> vsdErrors(const cv::Mat& testDepth, const cv::Mat& estDepth,
                              const cv::Mat& gtDepth, const CameraIntrinsics& camera, double delta,
                              const std::vector<double>& taus);

}  // namespace gts
