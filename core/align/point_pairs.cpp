#include "gts/align/point_pairs.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <string>

#include "gts/common/error.h"
#include "gts/common/numbers.h"

namespace gts {

namespace {

// Points whose spread across their principal line is below this fraction of their spread
// along it (or that are all within kCoincident of their centroid) leave the rotation about that
// line to noise: a click 1 mm off a 10 cm line should not decide an object's orientation.
constexpr double kCollinear = 0.01;
constexpr double kCoincident = 1e-6;  // metres

std::string metres(double v) {
  return formatGeneral(v * 1000, 3) + " mm";
}

void requireSpread(const Eigen::Matrix3Xd& p, const char* side) {
  const Eigen::Vector3d mean = p.rowwise().mean();
  const Eigen::Matrix3Xd c = p.colwise() - mean;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(c * c.transpose() / double(p.cols()));
  // Eigenvalues ascending: standard deviations along the principal axes, largest last.
  const double along = std::sqrt(std::max(0.0, eig.eigenvalues()[2]));
  const double across = std::sqrt(std::max(0.0, eig.eigenvalues()[1]));
  if (along < kCoincident)
    throw Error(std::string("point pairs: the ") + side +
                " points all coincide; pick points spread over the object");
  if (across < kCollinear * along || across < kCoincident)
    throw Error(std::string("point pairs: the ") + side + " points are (nearly) collinear (" +
                metres(across) + " off their line over a spread of " + metres(along) +
                "); pick at least one point away from the line");
}

}  // namespace

PointPairFit fitPoseFromPointPairs(const std::vector<Eigen::Vector3d>& modelPoints,
                                   const std::vector<Eigen::Vector3d>& scenePoints) {
  if (modelPoints.size() != scenePoints.size())
    throw Error("point pairs: " + std::to_string(modelPoints.size()) + " model points but " +
                std::to_string(scenePoints.size()) + " scene points; they must pair up");
  const int n = static_cast<int>(modelPoints.size());
  if (n < 3)
    throw Error("point pairs: need at least 3 pairs to fix a pose, got " + std::to_string(n));
  Eigen::Matrix3Xd src(3, n), dst(3, n);
  for (int i = 0; i < n; ++i) {
    if (!modelPoints[i].allFinite() || !scenePoints[i].allFinite())
      throw Error("point pairs: pair " + std::to_string(i + 1) + " has a non-finite coordinate");
    src.col(i) = modelPoints[i];
    dst.col(i) = scenePoints[i];
  }
  requireSpread(src, "model");
  requireSpread(dst, "scene");

  PointPairFit fit;
  fit.pose.matrix() = Eigen::umeyama(src, dst, false);
  fit.pairErrors.resize(n);
  double sum = 0;
  for (int i = 0; i < n; ++i) {
    fit.pairErrors[i] = (fit.pose * modelPoints[i] - scenePoints[i]).norm();
    sum += fit.pairErrors[i] * fit.pairErrors[i];
  }
  fit.rmsError = std::sqrt(sum / n);
  return fit;
}

}  // namespace gts
