// GCC 12 reports a false -Warray-bounds inside Eigen's SSE loads of 3-vectors (Umeyama and
// PCL's estimators) that PCL's ICP templates instantiate; it must be off where Eigen is first
// included, hence before everything.
#pragma GCC diagnostic ignored "-Warray-bounds"

#include "gts/align/icp_snap.h"

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/registration/correspondence_rejection_surface_normal.h>
#include <pcl/registration/icp.h>

#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "gts/common/error.h"
#include "gts/common/numbers.h"
#include "icp_parts.h"
#include "nearest_grid.h"
#include "scene_points.h"
#include "surface_samples.h"

namespace gts {

namespace {

using Cloud = pcl::PointCloud<pcl::PointNormal>;
using align::NearestGrid;

constexpr double kPi = 3.14159265358979323846;
// A model sample faces the camera when its normal is within ~87 degrees of the ray back to the
// camera; steeper samples are kept out because a sensor rarely sees such surfaces.
constexpr double kFacingCos = 0.05;

// PCL keeps the iteration count protected; the result reports it.
class SnapIcp
    : public pcl::IterativeClosestPointWithNormals<pcl::PointNormal, pcl::PointNormal, float> {
 public:
  int iterations() const { return nr_iterations_; }
};

pcl::PointNormal makePoint(const Eigen::Vector3f& p, const Eigen::Vector3f& n) {
  pcl::PointNormal q;
  q.x = p.x();
  q.y = p.y();
  q.z = p.z();
  q.normal_x = n.x();
  q.normal_y = n.y();
  q.normal_z = n.z();
  q.curvature = 0;
  return q;
}

// The camera-facing model samples under `pose`, in the work frame (camera frame shifted by
// -origin: ICP's linearised step and float coordinates behave best near the object).
struct FacingModel {
  Cloud::Ptr cloud{new Cloud};
  std::vector<Eigen::Vector3f> points;  // the same positions, for the grid
};
FacingModel facingModel(const align::SurfaceSamples& s, const Eigen::Isometry3d& pose,
                        const Eigen::Vector3d& origin) {
  FacingModel out;
  out.cloud->reserve(s.points.size());
  out.points.reserve(s.points.size());
  const Eigen::Matrix3d r = pose.linear();
  for (std::size_t i = 0; i < s.points.size(); ++i) {
    const Eigen::Vector3d p = pose * s.points[i].cast<double>();
    const Eigen::Vector3d n = r * s.normals[i].cast<double>();
    if (-n.dot(p) <= kFacingCos * p.norm()) continue;
    out.points.push_back((p - origin).cast<float>());
    out.cloud->push_back(makePoint(out.points.back(), n.cast<float>()));
  }
  return out;
}

struct Fit {
  double rms = std::numeric_limits<double>::quiet_NaN();
  int inliers = 0;
};

// The residual both before and after: RMS distance of the inlying observed points to the
// tangent plane of their nearest model sample.
Fit measure(const Cloud& scene, const FacingModel& model, double maxDistance, double minNormalCos) {
  Fit fit;
  if (model.points.empty()) return fit;
  const NearestGrid grid(model.points, static_cast<float>(maxDistance));
  double sum = 0;
  for (const pcl::PointNormal& s : scene) {
    float d2 = 0;
    const int j = grid.nearest(s.getVector3fMap(), static_cast<float>(maxDistance), &d2);
    if (j < 0) continue;
    const pcl::PointNormal& m = (*model.cloud)[j];
    const Eigen::Vector3f sn = s.getNormalVector3fMap(), mn = m.getNormalVector3fMap();
    if (sn.dot(mn) < minNormalCos) continue;
    const double d = mn.dot(s.getVector3fMap() - m.getVector3fMap());
    sum += d * d;
    ++fit.inliers;
  }
  if (fit.inliers > 0) fit.rms = std::sqrt(sum / fit.inliers);
  return fit;
}

void validate(const cv::Mat& cloud, const Mesh& mesh, const Eigen::Isometry3d& pose,
              const SnapOptions& o) {
  if (cloud.empty()) throw Error("snap: the cloud is empty");
  if (cloud.type() != CV_32FC3)
    throw Error("snap: the cloud must be CV_32FC3 (organized camera-frame XYZ in metres), not " +
                cv::typeToString(cloud.type()));
  if (mesh.empty()) throw Error("snap: the mesh is empty (no vertices or no triangles)");
  if (!pose.matrix().allFinite()) throw Error("snap: the initial pose is not finite");
  // Loose: poses read from text files carry only a few digits (they are re-orthonormalized).
  const Eigen::Matrix3d r = pose.linear();
  if ((r.transpose() * r - Eigen::Matrix3d::Identity()).norm() > 1e-3 || r.determinant() < 0)
    throw Error("snap: the initial pose's rotation is not a rotation (not orthonormal)");
  auto positive = [](double v) { return std::isfinite(v) && v > 0; };
  if (!std::isfinite(o.cropMargin) || o.cropMargin < 0)
    throw Error("snap options: cropMargin must be finite and >= 0");
  if (!positive(o.maxCorrespondenceDistance) || !positive(o.finalCorrespondenceDistance) ||
      o.finalCorrespondenceDistance > o.maxCorrespondenceDistance)
    throw Error("snap options: need 0 < finalCorrespondenceDistance <= maxCorrespondenceDistance");
  if (o.stages < 1 || o.maxIterationsPerStage < 1)
    throw Error("snap options: stages and maxIterationsPerStage must be at least 1");
  if (!positive(o.maxNormalAngleDeg) || o.maxNormalAngleDeg > 180)
    throw Error("snap options: maxNormalAngleDeg must be in (0, 180]");
  if (o.modelSamples < 10 || o.maxScenePoints < 6 || o.minInliers < 6)
    throw Error(
        "snap options: need modelSamples >= 10, maxScenePoints >= 6 and minInliers >= 6 (a "
        "rigid pose has six unknowns)");
  if (!std::isfinite(o.convergenceTranslation) || o.convergenceTranslation < 0 ||
      !std::isfinite(o.convergenceRotationDeg) || o.convergenceRotationDeg < 0)
    throw Error("snap options: convergence thresholds must be finite and >= 0");
}

std::string mm(double metres) {
  return formatFixed(metres * 1000, 1) + " mm";
}

std::string deg(double radians) {
  return formatFixed(radians * 180 / kPi, 1) + " deg";
}

using Convergence = pcl::registration::DefaultConvergenceCriteria<float>;

bool settled(Convergence::ConvergenceState s) {
  return s == Convergence::CONVERGENCE_CRITERIA_TRANSFORM ||
         s == Convergence::CONVERGENCE_CRITERIA_ABS_MSE ||
         s == Convergence::CONVERGENCE_CRITERIA_REL_MSE;
}

Eigen::Isometry3d orthonormalized(const Eigen::Isometry3d& pose) {
  Eigen::Isometry3d out = pose;
  out.linear() = Eigen::Quaterniond(pose.linear()).normalized().toRotationMatrix();
  return out;
}

}  // namespace

bool improves(const SnapResult& r) {
  if (r.inliersAfter <= 0) return false;
  if (r.inliersBefore <= 0) return true;  // nothing was supported before
  const double support = double(r.inliersAfter) / double(r.inliersBefore);
  if (support >= 1.05) return true;
  return support >= 0.95 && std::isfinite(r.residualAfter) && std::isfinite(r.residualBefore) &&
         r.residualAfter < r.residualBefore;
}

SnapResult snapPose(const cv::Mat& cloud, const Mesh& mesh, const Eigen::Isometry3d& initialPose,
                    const SnapOptions& options) {
  validate(cloud, mesh, initialPose, options);
  const SnapOptions& o = options;
  const align::SurfaceSamples samples = align::sampleSurface(mesh, o.modelSamples, o.seed);

  SnapResult result;
  result.pose = initialPose;
  result.residualBefore = result.residualAfter = std::numeric_limits<double>::quiet_NaN();

  const Eigen::Isometry3d start = orthonormalized(initialPose);
  const align::ScenePoints observed =
      align::gatherScenePoints(cloud, start, samples.bounds, o.cropMargin, o.maxScenePoints);
  result.scenePoints = static_cast<int>(observed.points.size());
  if (result.scenePoints < o.minInliers) {
    result.message = "only " + std::to_string(result.scenePoints) +
                     " usable observed points within " + mm(o.cropMargin) +
                     " of the model's bounding box (need " + std::to_string(o.minInliers) +
                     "): place the model over its object in the cloud first";
    return result;
  }

  const Eigen::Vector3d origin = start * samples.bounds.center().cast<double>();
  Cloud::Ptr scene(new Cloud);
  scene->reserve(observed.points.size());
  for (std::size_t i = 0; i < observed.points.size(); ++i)
    scene->push_back(
        makePoint((observed.points[i].cast<double>() - origin).cast<float>(), observed.normals[i]));

  const double minNormalCos = std::cos(o.maxNormalAngleDeg * kPi / 180);
  Eigen::Isometry3d shift = Eigen::Isometry3d::Identity();  // camera -> work frame
  shift.translation() = -origin;

  FacingModel model = facingModel(samples, start, origin);
  const Fit before = measure(*scene, model, o.maxCorrespondenceDistance, minNormalCos);
  result.residualBefore = before.rms;
  result.inliersBefore = before.inliers;
  result.modelPoints = static_cast<int>(model.points.size());
  if (before.inliers < o.minInliers) {
    result.message = "only " + std::to_string(before.inliers) + " observed points within " +
                     mm(o.maxCorrespondenceDistance) + " of the model's surface (need " +
                     std::to_string(o.minInliers) +
                     "): place the model over its object in the cloud first";
    return result;
  }

  // Stages: the correspondence distance shrinks geometrically, so the first stage can pull the
  // model in from a rough placement and the last one ignores points that belong to neighbours.
  Eigen::Isometry3d pose = start;
  bool lastSettled = false, lost = false;
  for (int stage = 0; stage < o.stages; ++stage) {
    const double t = o.stages > 1 ? double(stage) / (o.stages - 1) : 0.0;
    const double distance =
        o.maxCorrespondenceDistance *
        std::pow(o.finalCorrespondenceDistance / o.maxCorrespondenceDistance, t);
    if (stage > 0) model = facingModel(samples, pose, origin);  // the facing side turns too
    if (model.points.size() < 3) {
      lost = true;
      break;
    }
    SnapIcp icp;
    icp.setTransformationEstimation(pcl::make_shared<align::DampedPointToPlane>());
    icp.setCorrespondenceEstimation(pcl::make_shared<align::GridCorrespondences>(
        std::make_shared<NearestGrid>(model.points, static_cast<float>(distance))));
    icp.setInputSource(scene);
    icp.setInputTarget(model.cloud);
    // The grid answers correspondences; keep PCL from building a kd-tree nobody queries.
    icp.setSearchMethodTarget(pcl::make_shared<pcl::search::KdTree<pcl::PointNormal>>(), true);
    icp.setMaxCorrespondenceDistance(distance);
    icp.setMaximumIterations(o.maxIterationsPerStage);
    icp.setTransformationEpsilon(o.convergenceTranslation * o.convergenceTranslation);
    icp.setTransformationRotationEpsilon(std::cos(o.convergenceRotationDeg * kPi / 180));
    auto normalsAgree = pcl::make_shared<pcl::registration::CorrespondenceRejectorSurfaceNormal>();
    normalsAgree->setThreshold(minNormalCos);
    icp.addCorrespondenceRejector(normalsAgree);
    Cloud aligned;
    icp.align(aligned);
    result.iterations += icp.iterations();
    const Convergence::ConvergenceState state = icp.getConvergeCriteria()->getConvergenceState();
    lastSettled = settled(state);
    // ICP moved the observed points onto the model: T * shift * scene = shift * pose * model.
    Eigen::Isometry3d step(icp.getFinalTransformation().cast<double>());
    pose = shift.inverse() * step.inverse() * shift * pose;
    pose = orthonormalized(pose);  // despite float steps
    if (state == Convergence::CONVERGENCE_CRITERIA_NO_CORRESPONDENCES) {
      lost = true;
      break;
    }
  }

  if (!lost) model = facingModel(samples, pose, origin);
  const Fit after =
      lost ? Fit{} : measure(*scene, model, o.maxCorrespondenceDistance, minNormalCos);
  result.residualAfter = after.rms;
  result.inliersAfter = after.inliers;
  if (lost || after.inliers < o.minInliers) {
    result.message = "ICP lost the object (" + std::to_string(after.inliers) +
                     " observed points near the model at the end, need " +
                     std::to_string(o.minInliers) + "); the pose was left unchanged";
    return result;
  }

  result.pose = pose;
  result.modelPoints = static_cast<int>(model.points.size());
  const Eigen::Vector3d centre = samples.bounds.center().cast<double>();
  const double moved = (pose * centre - start * centre).norm();
  const double turned = Eigen::AngleAxisd(start.linear().transpose() * pose.linear()).angle();
  const std::string summary = "moved " + mm(moved) + " and " + deg(turned) + ", residual " +
                              mm(result.residualBefore) + " -> " + mm(result.residualAfter) + " (" +
                              std::to_string(result.inliersBefore) + " -> " +
                              std::to_string(result.inliersAfter) + " inliers)";
  result.converged = lastSettled;
  if (lastSettled)
    result.message = "snapped in " + std::to_string(result.iterations) + " iterations: " + summary;
  else
    result.message = "ICP did not settle within " + std::to_string(o.maxIterationsPerStage) +
                     " iterations of the last stage; the pose is its last iterate: " + summary;
  return result;
}

}  // namespace gts
