// Pose errors as the BOP toolkit defines them, on hand-computed fixtures: a square of four
// points (a box seen from above) and a ring of points (a can's rim, symmetric about its axis).
#include <gtest/gtest.h>

#include <cmath>

#include "gts/common/error.h"
#include "gts/eval/pose_error.h"

namespace gts {
namespace {

constexpr double kPi = 3.14159265358979323846;

Eigen::Isometry3d pose(double angleZDeg, const Eigen::Vector3d& t) {
  Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
  p.linear() = Eigen::AngleAxisd(angleZDeg * kPi / 180.0, Eigen::Vector3d::UnitZ()).matrix();
  p.translation() = t;
  return p;
}

// Corners of a 2 cm square in the model's z = 0 plane.
std::vector<Eigen::Vector3d> square() {
  return {{0.01, 0.01, 0}, {-0.01, 0.01, 0}, {-0.01, -0.01, 0}, {0.01, -0.01, 0}};
}

// 360 points on a circle of radius r about the axis (0, 0, 1) through `centre`.
std::vector<Eigen::Vector3d> ring(double r, const Eigen::Vector3d& centre) {
  std::vector<Eigen::Vector3d> out;
  for (int i = 0; i < 360; ++i)
    out.push_back(centre +
                  r * Eigen::Vector3d(std::cos(i * kPi / 180), std::sin(i * kPi / 180), 0));
  return out;
}

const Eigen::Vector3d kAt(0, 0, 1.0);  // 1 m in front of the camera

TEST(PoseError, TranslationAndRotation) {
  const Eigen::Isometry3d gt = pose(0, kAt);
  const Eigen::Isometry3d est = pose(90, kAt + Eigen::Vector3d(0.003, 0.004, 0));
  EXPECT_NEAR(translationError(est, gt), 0.005, 1e-12);
  EXPECT_NEAR(rotationErrorDeg(est, gt), 90.0, 1e-9);
  EXPECT_NEAR(rotationErrorDeg(pose(180, kAt), gt), 180.0, 1e-6);  // acos at its clamp
  EXPECT_NEAR(rotationErrorDeg(gt, gt), 0.0, 1e-6);
}

TEST(PoseError, AddAndAddS) {
  const Eigen::Isometry3d gt = pose(0, kAt);
  // Shifted 2 mm: every point 2 mm off.
  EXPECT_NEAR(addError(pose(0, kAt + Eigen::Vector3d(0.002, 0, 0)), gt, square()), 0.002, 1e-12);
  // Turned half a turn: each corner lands on the opposite one, 2 * sqrt(2) cm away, yet the
  // square covers itself (ADD-S 0).
  const Eigen::Isometry3d turned = pose(180, kAt);
  EXPECT_NEAR(addError(turned, gt, square()), 0.02 * std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(addsError(turned, gt, square()), 0.0, 1e-9);
  // A quarter turn and 1 mm up out of the plane: the nearest corner is 1 mm away.
  EXPECT_NEAR(addsError(pose(90, kAt + Eigen::Vector3d(0, 0, 0.001)), gt, square()), 0.001, 1e-9);
  EXPECT_THROW(addError(gt, gt, {}), Error);
  EXPECT_THROW(addsError(gt, gt, {}), Error);
}

TEST(PoseError, MssdTakesTheDiscreteSymmetries) {
  const Eigen::Isometry3d gt = pose(0, kAt);
  const Eigen::Isometry3d turned = pose(180, kAt);
  // Without symmetries the half turn is 2 * sqrt(2) cm off at its worst point.
  EXPECT_NEAR(mssdError(turned, gt, square(), {}), 0.02 * std::sqrt(2.0), 1e-12);
  const auto syms = symmetryTransformations({pose(180, Eigen::Vector3d::Zero())}, {});
  ASSERT_EQ(syms.size(), 2u);  // the identity and the half turn
  EXPECT_NEAR(mssdError(turned, gt, square(), syms), 0.0, 1e-12);
  // A shift is not explained by any symmetry: its size stays.
  const Eigen::Isometry3d shifted = pose(180, kAt + Eigen::Vector3d(0, 0.003, 0));
  EXPECT_NEAR(mssdError(shifted, gt, square(), syms), 0.003, 1e-12);
}

TEST(PoseError, ContinuousSymmetriesAreDiscretisedAsTheToolkitDoes) {
  // BOP's step 0.01: ceil(pi / 0.01) = 315 rotations, 360/315 degrees apart.
  const ContinuousSymmetry aboutZ;
  const auto syms = symmetryTransformations({}, {aboutZ});
  ASSERT_EQ(syms.size(), 315u);
  EXPECT_NEAR(rotationErrorDeg(syms[1], syms[0]), 360.0 / 315.0, 1e-9);
  // With a discrete symmetry too: every combination.
  EXPECT_EQ(symmetryTransformations({pose(180, Eigen::Vector3d::Zero())}, {aboutZ}).size(), 630u);
  // A can turned 37 degrees about its axis: the nearest discretised rotation is 32 steps, and
  // the rim's points are 2 r sin(residual / 2) from where it puts them.
  const double r = 0.05;
  const auto rim = ring(r, Eigen::Vector3d::Zero());
  const Eigen::Isometry3d gt = pose(0, kAt);
  const double residual = (37.0 - 32.0 * 360.0 / 315.0) * kPi / 180.0;
  EXPECT_NEAR(mssdError(pose(37, kAt), gt, rim, syms), 2 * r * std::sin(residual / 2), 1e-9);
  // Seen 1 m away by a 525 px focal length, the same residual is that many pixels at most.
  const CameraIntrinsics kinect;
  const double px = mspdError(pose(37, kAt), gt, kinect, rim, syms);
  EXPECT_GT(px, 0.0);
  EXPECT_LT(px, kinect.fx * 2 * r * std::sin(residual / 2) / (1.0 - 0.001) + 1e-9);
  // Without the symmetry the turn is the chord of 37 degrees.
  EXPECT_NEAR(mssdError(pose(37, kAt), gt, rim, {}), 2 * r * std::sin(37.0 * kPi / 360.0), 1e-4);
}

TEST(PoseError, AContinuousSymmetryAboutAnOffsetAxis) {
  // A ring around (1 cm, 0, 0), symmetric about the z axis through that point: turning the
  // model by a whole number of steps about that axis costs nothing.
  const Eigen::Vector3d centre(0.01, 0, 0);
  ContinuousSymmetry sym;
  sym.offset = centre;
  const auto syms = symmetryTransformations({}, {sym});
  const auto rim = ring(0.04, centre);
  const Eigen::Isometry3d gt = pose(0, kAt);
  Eigen::Isometry3d aboutOffset = Eigen::Isometry3d::Identity();
  aboutOffset.linear() =
      Eigen::AngleAxisd(10 * 2 * kPi / 315, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  aboutOffset.translation() = centre - aboutOffset.linear() * centre;
  const Eigen::Isometry3d est = gt * aboutOffset;
  EXPECT_NEAR(mssdError(est, gt, rim, syms), 0.0, 1e-12);
  // The same turn about the model's origin moves the ring's centre: no symmetry explains that.
  const Eigen::Isometry3d wrong = gt * Eigen::Isometry3d(aboutOffset.linear());
  EXPECT_GT(mssdError(wrong, gt, rim, syms), 0.001);
  ContinuousSymmetry noAxis;
  noAxis.axis = Eigen::Vector3d::Zero();
  EXPECT_THROW(symmetryTransformations({}, {noAxis}), Error);
}

TEST(PoseError, MspdIsInPixels) {
  // The square 1 m away shifted 1 cm sideways: fx * 1 cm / 1 m = 5.25 px for every point.
  const CameraIntrinsics kinect;
  const Eigen::Isometry3d gt = pose(0, kAt);
  const Eigen::Isometry3d est = pose(0, kAt + Eigen::Vector3d(0.01, 0, 0));
  EXPECT_NEAR(mspdError(est, gt, kinect, square(), {}), 5.25, 1e-9);
  // A half turn with the square's symmetry: nothing.
  const auto syms = symmetryTransformations({pose(180, Eigen::Vector3d::Zero())}, {});
  EXPECT_NEAR(mspdError(pose(180, kAt), gt, kinect, square(), syms), 0.0, 1e-9);
}

}  // namespace
}  // namespace gts

namespace gts {
namespace {

// VSD on 10 x 10 depth images, against counts done by hand.
CameraIntrinsics tinyCamera() {
  CameraIntrinsics k;
  k.fx = k.fy = 10;
  k.cx = k.cy = 4.5;
  k.width = k.height = 10;
  return k;
}

cv::Mat columns(int from, int to, float z) {
  cv::Mat d(10, 10, CV_32F, cv::Scalar(0));
  d.colRange(from, to + 1).setTo(z);
  return d;
}

TEST(Vsd, HandCountedCases) {
  const CameraIntrinsics k = tinyCamera();
  const cv::Mat none(10, 10, CV_32F, cv::Scalar(0));
  const std::vector<double> taus = {0.02, 0.05};
  // The estimate where the truth is and the test agrees: no discrepancy.
  const cv::Mat gt = columns(0, 4, 1.0f);
  EXPECT_EQ(vsdErrors(gt, gt, gt, k, 0.015, taus), (std::vector<double>{0, 0}));
  // Overlapping in columns 2-4 of 0-6, same depth, no test depth (everything visible): the
  // 40 pixels covered by only one of them cost, of the 70 in the union.
  const cv::Mat est = columns(2, 6, 1.0f);
  for (double e : vsdErrors(none, est, gt, k, 0.015, taus))
    EXPECT_DOUBLE_EQ(e, 40.0 / 70.0);
  // 3 cm behind the truth: the estimate counts as visible where the truth is (it covers it), and
  // every pixel's distances differ by at least 3 cm - a cost at tau 2 cm, none at 5 cm.
  const cv::Mat behind = columns(0, 4, 1.03f);
  const auto e = vsdErrors(gt, behind, gt, k, 0.015, taus);
  EXPECT_DOUBLE_EQ(e[0], 1.0);
  EXPECT_DOUBLE_EQ(e[1], 0.0);
  // Both hidden behind a nearer surface: nothing visible, the error is 1 by definition.
  const cv::Mat occluder(10, 10, CV_32F, cv::Scalar(0.5f));
  EXPECT_EQ(vsdErrors(occluder, gt, gt, k, 0.015, taus), (std::vector<double>{1, 1}));
  // Disjoint: all union, no intersection.
  EXPECT_EQ(vsdErrors(none, columns(6, 9, 1.0f), gt, k, 0.015, taus), (std::vector<double>{1, 1}));
  EXPECT_THROW(vsdErrors(none, cv::Mat(5, 5, CV_32F), gt, k, 0.015, taus), Error);
}

TEST(Vsd, DistancesAreAlongTheRayNotDepth) {
  // One pixel far off the axis (x = 0: 4.5 px left of the centre at f = 10): a 2.0 cm depth
  // difference is 2.0 * sqrt(1 + 0.45^2 + 0.45^2) = 2.38 cm along the ray, which tau = 2.2 cm
  // counts and a depth difference would not.
  const CameraIntrinsics k = tinyCamera();
  cv::Mat gt(10, 10, CV_32F, cv::Scalar(0)), est(10, 10, CV_32F, cv::Scalar(0));
  gt.at<float>(0, 0) = 1.0f;
  est.at<float>(0, 0) = 1.02f;
  const cv::Mat none(10, 10, CV_32F, cv::Scalar(0));
  EXPECT_DOUBLE_EQ(vsdErrors(none, est, gt, k, 0.05, {0.022})[0], 1.0);
  EXPECT_DOUBLE_EQ(vsdErrors(none, est, gt, k, 0.05, {0.025})[0], 0.0);
}

}  // namespace
}  // namespace gts
