// Rough placement from picked point pairs: exact recovery, least squares under noise, per-pair
// errors that point at a bad pick, and refusal of pairs that cannot fix a pose.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "gts/align/point_pairs.h"
#include "gts/common/error.h"

namespace gts {
namespace {

constexpr double kPi = 3.14159265358979323846;

Eigen::Isometry3d knownPose() {
  Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
  p.linear() =
      Eigen::AngleAxisd(1.1, Eigen::Vector3d(0.3, -0.8, 0.5).normalized()).toRotationMatrix();
  p.translation() = Eigen::Vector3d(0.12, -0.07, 0.85);
  return p;
}

std::vector<Eigen::Vector3d> transformed(const Eigen::Isometry3d& pose,
                                         const std::vector<Eigen::Vector3d>& points) {
  std::vector<Eigen::Vector3d> out;
  for (const auto& p : points)
    out.push_back(pose * p);
  return out;
}

double angleDeg(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle() * 180 / kPi;
}

std::string thrownMessage(const std::vector<Eigen::Vector3d>& m,
                          const std::vector<Eigen::Vector3d>& s) {
  try {
    fitPoseFromPointPairs(m, s);
  } catch (const Error& e) {
    return e.what();
  }
  return "(nothing thrown)";
}

TEST(PointPairs, RecoversAKnownTransformFromThreePairs) {
  const std::vector<Eigen::Vector3d> model{{0.05, 0, 0}, {0, 0.04, 0.01}, {-0.03, -0.02, 0.06}};
  const Eigen::Isometry3d truth = knownPose();
  const PointPairFit fit = fitPoseFromPointPairs(model, transformed(truth, model));
  EXPECT_LT((fit.pose.matrix() - truth.matrix()).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT(fit.rmsError, 1e-9);
  ASSERT_EQ(fit.pairErrors.size(), 3u);
  for (double e : fit.pairErrors)
    EXPECT_LT(e, 1e-9);
  EXPECT_NEAR(fit.pose.linear().determinant(), 1.0, 1e-12);
}

TEST(PointPairs, LeastSquaresFromSixNoisyPairs) {
  const std::vector<Eigen::Vector3d> model{{0.06, 0, 0},      {-0.06, 0, 0},
                                           {0, 0.04, 0},      {0, -0.04, 0.02},
                                           {0.02, 0.01, 0.1}, {-0.03, 0.03, 0.05}};
  const Eigen::Isometry3d truth = knownPose();
  std::vector<Eigen::Vector3d> scene = transformed(truth, model);
  std::mt19937_64 rng(5);
  std::normal_distribution<double> noise(0.0, 0.001);  // 1 mm picking noise
  for (auto& p : scene)
    p += Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
  const PointPairFit fit = fitPoseFromPointPairs(model, scene);
  EXPECT_LT((fit.pose.translation() - truth.translation()).norm(), 0.002);
  EXPECT_LT(angleDeg(fit.pose, truth), 2.0);
  EXPECT_GT(fit.rmsError, 0.0002);
  EXPECT_LT(fit.rmsError, 0.002);
  // The reported figures are those of the returned pose.
  double sum = 0;
  ASSERT_EQ(fit.pairErrors.size(), model.size());
  for (std::size_t i = 0; i < model.size(); ++i) {
    EXPECT_NEAR(fit.pairErrors[i], (fit.pose * model[i] - scene[i]).norm(), 1e-12);
    sum += fit.pairErrors[i] * fit.pairErrors[i];
  }
  EXPECT_NEAR(fit.rmsError, std::sqrt(sum / model.size()), 1e-12);
  // Least squares: the true pose fits the noisy pairs no better.
  double truthSum = 0;
  for (std::size_t i = 0; i < model.size(); ++i)
    truthSum += (truth * model[i] - scene[i]).squaredNorm();
  EXPECT_LE(sum, truthSum + 1e-15);
}

TEST(PointPairs, ABadPickHasTheLargestError) {
  const std::vector<Eigen::Vector3d> model{
      {0.06, 0, 0}, {-0.06, 0, 0}, {0, 0.04, 0}, {0, -0.04, 0.02}, {0.02, 0.01, 0.1}};
  std::vector<Eigen::Vector3d> scene = transformed(knownPose(), model);
  scene[2] += Eigen::Vector3d(0.02, 0, 0);  // clicked 2 cm off
  const PointPairFit fit = fitPoseFromPointPairs(model, scene);
  for (std::size_t i = 0; i < model.size(); ++i) {
    if (i == 2) continue;
    EXPECT_GT(fit.pairErrors[2], fit.pairErrors[i]) << "pair " << i;
  }
}

TEST(PointPairs, NeverReturnsAReflection) {
  // A mirrored scene is best matched by a reflection; a rigid fit must stay a rotation.
  const std::vector<Eigen::Vector3d> model{{0.05, 0, 0}, {0, 0.05, 0}, {0, 0, 0.05}, {0, 0, 0}};
  std::vector<Eigen::Vector3d> scene = model;
  for (auto& p : scene)
    p.x() = -p.x();
  const PointPairFit fit = fitPoseFromPointPairs(model, scene);
  EXPECT_NEAR(fit.pose.linear().determinant(), 1.0, 1e-9);
  EXPECT_GT(fit.rmsError, 0.005);
}

TEST(PointPairs, RefusesPairsThatCannotFixAPose) {
  const Eigen::Isometry3d truth = knownPose();
  const std::vector<Eigen::Vector3d> two{{0, 0, 0}, {0.1, 0, 0}};
  EXPECT_THROW(fitPoseFromPointPairs(two, transformed(truth, two)), Error);
  EXPECT_NE(thrownMessage(two, transformed(truth, two)).find("at least 3"), std::string::npos);

  const std::vector<Eigen::Vector3d> three{{0, 0, 0}, {0.1, 0, 0}, {0, 0.1, 0}};
  EXPECT_NE(thrownMessage(three, transformed(truth, two)).find("pair up"), std::string::npos);

  const std::vector<Eigen::Vector3d> collinear{{0, 0, 0}, {0.05, 0, 0}, {0.1, 0, 0}, {0.2, 0, 0}};
  EXPECT_NE(thrownMessage(collinear, transformed(truth, collinear)).find("collinear"),
            std::string::npos);
  // Nearly collinear: 0.1 mm off a 10 cm line.
  const std::vector<Eigen::Vector3d> nearly{{0, 0, 0}, {0.05, 0.0001, 0}, {0.1, 0, 0}};
  EXPECT_NE(thrownMessage(nearly, transformed(truth, nearly)).find("collinear"), std::string::npos);
  // Fine on the model side, collinear on the scene side.
  const std::vector<Eigen::Vector3d> line3(collinear.begin(), collinear.begin() + 3);
  EXPECT_NE(thrownMessage(three, transformed(truth, line3)).find("scene points are"),
            std::string::npos);

  const std::vector<Eigen::Vector3d> same(4, Eigen::Vector3d(0.01, 0.02, 0.03));
  EXPECT_NE(thrownMessage(same, transformed(truth, same)).find("coincide"), std::string::npos);

  std::vector<Eigen::Vector3d> nan = three;
  nan[1].y() = std::nan("");
  EXPECT_NE(thrownMessage(nan, transformed(truth, three)).find("non-finite"), std::string::npos);
}

}  // namespace
}  // namespace gts
