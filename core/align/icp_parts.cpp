// GCC 12 reports a false -Warray-bounds inside Eigen's SSE loads of 3-vectors that PCL's
// registration templates instantiate; it must be off where Eigen is first included.
#pragma GCC diagnostic ignored "-Warray-bounds"

#include "icp_parts.h"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace gts::align {

namespace {

// Tikhonov damping as a fraction of the mean eigenvalue of the normal equations: a direction
// constrained a thousand times less than average barely moves, a well-constrained one is
// slowed by about 0.1 %.
constexpr double kDamping = 1e-3;
// Weight of point-to-point rows added to the point-to-plane ones. Point-to-plane alone exerts no
// force along a face, so a box showing two faces (or an occluded one) keeps whatever slide along
// their common edge it started with; the observed points beyond the model's end, matched to the
// samples at its edge, pull it back. Small, so it barely biases the well-constrained directions.
constexpr double kPointWeight = 0.1;

}  // namespace

GridCorrespondences::GridCorrespondences(std::shared_ptr<const NearestGrid> grid)
    : grid_(std::move(grid)) {
  corr_name_ = "GridCorrespondences";
}

void GridCorrespondences::determineCorrespondences(pcl::Correspondences& out, double maxDistance) {
  out.clear();
  if (!input_) return;
  out.reserve(input_->size());
  for (std::size_t i = 0; i < input_->size(); ++i) {
    float d2 = 0;
    const int j = grid_->nearest((*input_)[i].getVector3fMap(), float(maxDistance), &d2);
    if (j >= 0) out.emplace_back(static_cast<int>(i), j, d2);
  }
}

void GridCorrespondences::determineReciprocalCorrespondences(pcl::Correspondences& out,
                                                             double maxDistance) {
  determineCorrespondences(out, maxDistance);
}

GridCorrespondences::Ptr GridCorrespondences::clone() const {
  return pcl::make_shared<GridCorrespondences>(*this);
}

void DampedPointToPlane::estimateRigidTransformation(
    const pcl::PointCloud<pcl::PointNormal>& source,
    const pcl::PointCloud<pcl::PointNormal>& target, const pcl::Correspondences& correspondences,
    Matrix4& transform) const {
  transform.setIdentity();
  if (correspondences.size() < 6) return;  // six unknowns
  // Rotation unknowns are scaled by the points' spread so that all six have units of length and
  // one damping factor suits both.
  double spread2 = 0;
  for (const pcl::Correspondence& c : correspondences)
    spread2 += source[c.index_query].getVector3fMap().cast<double>().squaredNorm();
  const double spread = std::max(0.01, std::sqrt(spread2 / correspondences.size()));

  Eigen::Matrix<double, 6, 6> ata = Eigen::Matrix<double, 6, 6>::Zero();
  Eigen::Matrix<double, 6, 1> atb = Eigen::Matrix<double, 6, 1>::Zero();
  Eigen::Matrix<double, 6, 1> a;
  for (const pcl::Correspondence& c : correspondences) {
    const Eigen::Vector3d s = source[c.index_query].getVector3fMap().cast<double>();
    const Eigen::Vector3d d = target[c.index_match].getVector3fMap().cast<double>();
    const Eigen::Vector3d n = target[c.index_match].getNormalVector3fMap().cast<double>();
    // n . (s + w x s + t - d) = 0, linear in the small rotation w and the translation t.
    a.head<3>() = s.cross(n) / spread;
    a.tail<3>() = n;
    const double b = n.dot(d - s);
    ata.selfadjointView<Eigen::Lower>().rankUpdate(a);
    atb += a * b;
    // The weak point-to-point rows: e . (s + w x s + t - d) = 0 for each axis e.
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d e = Eigen::Vector3d::Unit(k);
      a.head<3>() = s.cross(e) / spread;
      a.tail<3>() = e;
      ata.selfadjointView<Eigen::Lower>().rankUpdate(a, kPointWeight * kPointWeight);
      atb += kPointWeight * kPointWeight * a * e.dot(d - s);
    }
  }
  ata = ata.selfadjointView<Eigen::Lower>();
  const double mu = kDamping * ata.trace() / 6;
  if (!(mu > 0)) return;
  const Eigen::Matrix<double, 6, 1> x =
      (ata + mu * Eigen::Matrix<double, 6, 6>::Identity()).ldlt().solve(atb);
  if (!x.allFinite()) return;
  const Eigen::Vector3d w = x.head<3>() / spread;
  Eigen::Matrix4d t = Eigen::Matrix4d::Identity();
  if (w.norm() > 0) t.topLeftCorner<3, 3>() = Eigen::AngleAxisd(w.norm(), w.normalized()).matrix();
  t.topRightCorner<3, 1>() = x.tail<3>();
  transform = t.cast<float>();
}

}  // namespace gts::align
