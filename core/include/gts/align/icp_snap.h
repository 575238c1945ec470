#pragma once
// "Snap": refines a roughly placed ground-truth pose onto the observed cloud by point-to-plane
// ICP (PCL's IterativeClosestPointWithNormals loop), for the GUI's Snap button on the selected
// instance and for the CLI. It keeps no state between calls, so it may run on a worker thread.
//
// Only observed points near the model take part: those within cropMargin of the posed model's
// bounding box, with a usable surface normal (estimated from the organized cloud), subsampled
// on a regular pixel grid to at most maxScenePoints. The model is an area-weighted sample of the
// mesh surface, of which only the side facing the camera is matched. ICP runs in stages whose
// correspondence distance shrinks from maxCorrespondenceDistance to finalCorrespondenceDistance;
// a correspondence is also rejected when the observed and model normals differ by more than
// maxNormalAngleDeg (this keeps the table an object stands on from pulling its sides outward).
// Each step is damped and carries weak point-to-point terms, so a direction the observed points
// do not fix (a can's turn about its axis) stays put instead of drifting, and a box showing
// only two faces is still held along their common edge by the ends of the observed faces.
#include <cstdint>
#include <string>

#include <Eigen/Geometry>
#include <opencv2/core/mat.hpp>

#include "gts/dataset/mesh.h"

namespace gts {

struct SnapOptions {
  double cropMargin = 0.02;                    // metres around the posed model's bounding box
  double maxCorrespondenceDistance = 0.015;    // metres, first stage (and the residual's)
  double finalCorrespondenceDistance = 0.005;  // metres, last stage
  int stages = 3;  // distances shrink geometrically between the two (one stage: the first)
  int maxIterationsPerStage = 25;
  double maxNormalAngleDeg = 45.0;  // observed vs model normal of a correspondence
  int modelSamples = 4000;    // surface samples of the whole mesh (about half face the camera)
  int maxScenePoints = 4000;  // observed points kept after the crop
  int minInliers = 50;        // fewer observed points near the model: no snap
  // ICP has converged when one step moves the model less than this (metres) and turns it less
  // than convergenceRotationDeg (or when the correspondences' mean squared distance stops
  // changing, PCL's other criterion).
  double convergenceTranslation = 1e-5;
  double convergenceRotationDeg = 0.01;
  std::uint64_t seed = 1;  // of the model surface samples
};

struct SnapResult {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  // model -> camera, metres
  // True when the last stage met the convergence criterion with at least minInliers inliers.
  // When false, `message` says why, and `pose` is the initial pose if there were too few
  // observed points (before or after), else the last iterate (ICP ran out of iterations).
  bool converged = false;
  // RMS point-to-plane distance (metres) of the inliers to the model surface: observed points
  // whose nearest camera-facing model sample is within maxCorrespondenceDistance and whose
  // normal agrees within maxNormalAngleDeg, measured to that sample's tangent plane. The same
  // observed points and the same rule are used before and after, so the two compare. NaN when
  // there are no inliers.
  double residualBefore = 0, residualAfter = 0;
  int inliersBefore = 0, inliersAfter = 0;
  int scenePoints = 0;  // observed points used (after crop, normal estimation, subsampling)
  int modelPoints = 0;  // camera-facing model samples at the final pose
  int iterations = 0;   // ICP iterations over all stages
  std::string message;  // always set: a one-line summary, or why it did not converge
};

// Whether the snapped pose fits the observed points better than the pose it started from, so
// that applying it is an improvement: clearly more support (5 % more inliers, as when a pose
// slides back onto its surface), or no less support (at most 5 % fewer inliers) with a lower
// residual. A second snap of a pose already in place gives a residual a hundredth of a
// millimetre either way; a worse one must not be applied.
bool improves(const SnapResult& result);

// `cloud`: organized CV_32FC3 camera-frame XYZ in metres, NaN = no measurement. `initialPose`:
// model -> camera. Throws gts::Error for invalid input (empty or non-CV_32FC3 cloud, empty or
// degenerate mesh, non-finite pose, nonsensical options); never for too few observed points,
// which is a result with converged = false.
SnapResult snapPose(const cv::Mat& cloud, const Mesh& mesh, const Eigen::Isometry3d& initialPose,
                    const SnapOptions& options = {});

}  // namespace gts
