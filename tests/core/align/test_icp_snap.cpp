// ICP snap on rendered tabletop views: a perturbed ground-truth pose must come back to within
// the 5 mm / 2 degrees, with a smaller residual; and the ways it must refuse.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "align_scene.h"
#include "gts/align/icp_snap.h"
#include "gts/common/error.h"

namespace gts {
namespace {

using aligntest::perturb;
using aligntest::poseError;
using aligntest::TableScene;

// 15 mm and 5 degrees, in directions that together cover every axis and sign.
struct Perturbation {
  Eigen::Vector3d shiftDirection, axis;
};
const Perturbation kPerturbations[] = {
    {{1, 0, 0}, {0, 0, 1}},  {{0, -1, 0}, {1, 0, 0}},    {{0, 0, 1}, {0, 1, 0}},
    {{1, 1, -1}, {1, 1, 0}}, {{-1, 0.5, 1}, {0, 1, -1}}, {{0.3, -1, -0.4}, {-1, 0.2, 0.6}},
};

Eigen::Isometry3d perturbed(const TableScene& s, const Perturbation& p) {
  return perturb(s.truth, 0.015 * p.shiftDirection.normalized(), p.axis, 5.0);
}

void expectSnapsBack(const cv::Mat& cloud, const TableScene& s, const char* what) {
  for (const Perturbation& p : kPerturbations) {
    const Eigen::Isometry3d start = perturbed(s, p);
    const auto e0 = poseError(start, s.truth);
    ASSERT_NEAR(e0.translation, 0.015, 1e-9);
    ASSERT_NEAR(e0.rotationDeg, 5.0, 1e-6);
    const SnapResult r = snapPose(cloud, *s.object, start);
    const auto e = poseError(r.pose, s.truth);
    SCOPED_TRACE(std::string(what) + ", shift " + std::to_string(p.shiftDirection.x()) + " " +
                 std::to_string(p.shiftDirection.y()) + " " + std::to_string(p.shiftDirection.z()) +
                 ": " + r.message);
    EXPECT_TRUE(r.converged);
    EXPECT_LT(e.translation, 0.005);
    EXPECT_LT(e.rotationDeg, 2.0);
    EXPECT_LT(r.residualAfter, r.residualBefore);
    EXPECT_GT(r.inliersAfter, r.inliersBefore);
    EXPECT_GT(r.iterations, 0);
    EXPECT_FALSE(r.message.empty());
  }
}

TEST(IcpSnap, RecoversPerturbedPoseOnCleanDepth) {
  const TableScene s;
  const cv::Mat cloud = s.cloud(false);
  expectSnapsBack(cloud, s, "clean");
  // On exact depth the snapped pose is far better than the acceptance bound.
  const SnapResult r = snapPose(cloud, *s.object, perturbed(s, kPerturbations[3]));
  const auto e = poseError(r.pose, s.truth);
  EXPECT_LT(e.translation, 0.001);
  EXPECT_LT(e.rotationDeg, 0.5);
  EXPECT_LT(r.residualAfter, 0.001);
  EXPECT_GT(r.residualBefore, 0.003);
}

TEST(IcpSnap, RecoversPerturbedPoseOnNoisySensorDepth) {
  const TableScene s;
  expectSnapsBack(s.cloud(false, 7), s, "noisy");
}

TEST(IcpSnap, RecoversPartlyOccludedObject) {
  const TableScene s;
  const double hidden = s.occludedFraction();
  ASSERT_GT(hidden, 0.2) << "the occluder should hide a good part of the object";
  ASSERT_LT(hidden, 0.7);
  expectSnapsBack(s.cloud(true, 11), s, "occluded");
}

TEST(IcpSnap, StaysAtTheTruePose) {
  const TableScene s;
  const SnapResult r = snapPose(s.cloud(false), *s.object, s.truth);
  EXPECT_TRUE(r.converged) << r.message;
  const auto e = poseError(r.pose, s.truth);
  EXPECT_LT(e.translation, 0.0005);
  EXPECT_LT(e.rotationDeg, 0.2);
  EXPECT_LT(r.residualBefore, 0.001);
  EXPECT_LE(r.residualAfter, r.residualBefore + 1e-4);
}

TEST(IcpSnap, IsDeterministic) {
  const TableScene s;
  const cv::Mat cloud = s.cloud(false, 3);
  const Eigen::Isometry3d start = perturbed(s, kPerturbations[1]);
  const SnapResult a = snapPose(cloud, *s.object, start), b = snapPose(cloud, *s.object, start);
  EXPECT_TRUE(a.pose.matrix() == b.pose.matrix());
  EXPECT_EQ(a.iterations, b.iterations);
  EXPECT_EQ(a.inliersAfter, b.inliersAfter);
}

TEST(IcpSnap, NoObservedPointsNearTheModelLeavesThePose) {
  const TableScene s;
  const cv::Mat cloud = s.cloud(false);
  // 30 cm towards the camera: in mid-air, nothing observed within the crop.
  Eigen::Isometry3d start = s.truth;
  start.translation() *= 0.6;
  const SnapResult r = snapPose(cloud, *s.object, start);
  EXPECT_FALSE(r.converged);
  EXPECT_TRUE(r.pose.matrix() == start.matrix()) << "pose must be left unchanged";
  EXPECT_EQ(r.inliersBefore, 0);
  EXPECT_EQ(r.scenePoints, 0);
  EXPECT_TRUE(std::isnan(r.residualBefore));
  EXPECT_NE(r.message.find("observed points"), std::string::npos) << r.message;

  // A cloud with no measurement at all: the same answer.
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const cv::Mat empty(480, 640, CV_32FC3, cv::Scalar(nan, nan, nan));
  const SnapResult e = snapPose(empty, *s.object, s.truth);
  EXPECT_FALSE(e.converged);
  EXPECT_TRUE(e.pose.matrix() == s.truth.matrix());
  EXPECT_FALSE(e.message.empty());
}

TEST(IcpSnap, TooFewPointsNearTheModelIsNotAnError) {
  const TableScene s;
  const cv::Mat full = s.cloud(false);
  // Keep only a 5 x 5 pixel patch of the object (25 points, fewer than minInliers = 50).
  const Eigen::Vector2d c = s.camera.project(s.truth.translation());
  const float nan = std::numeric_limits<float>::quiet_NaN();
  cv::Mat sparse(full.size(), CV_32FC3, cv::Scalar(nan, nan, nan));
  const cv::Rect patch(static_cast<int>(c.x()) - 2, static_cast<int>(c.y()) - 2, 5, 5);
  full(patch).copyTo(sparse(patch));
  const Eigen::Isometry3d start = perturbed(s, kPerturbations[0]);
  const SnapResult r = snapPose(sparse, *s.object, start);
  EXPECT_FALSE(r.converged);
  EXPECT_TRUE(r.pose.matrix() == start.matrix());
  EXPECT_NE(r.message.find("need 50"), std::string::npos) << r.message;
}

TEST(IcpSnap, RefusesInvalidInput) {
  const TableScene s;
  const cv::Mat cloud = s.cloud(false);
  EXPECT_THROW(snapPose(cloud, Mesh{}, s.truth), Error);
  EXPECT_THROW(snapPose(cv::Mat(), *s.object, s.truth), Error);
  EXPECT_THROW(snapPose(cv::Mat(480, 640, CV_32F, cv::Scalar(1)), *s.object, s.truth), Error);
  EXPECT_THROW(snapPose(cv::Mat(480, 640, CV_64FC3, cv::Scalar(0, 0, 1)), *s.object, s.truth),
               Error);
  Eigen::Isometry3d bad = s.truth;
  bad.translation().x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(snapPose(cloud, *s.object, bad), Error);
  Eigen::Isometry3d scaled = s.truth;
  scaled.linear() *= 2.0;
  EXPECT_THROW(snapPose(cloud, *s.object, scaled), Error);
  Mesh broken = *s.object;
  broken.triangles.push_back({0, 1, static_cast<int>(broken.vertices.size())});
  EXPECT_THROW(snapPose(cloud, broken, s.truth), Error);
  SnapOptions o;
  o.finalCorrespondenceDistance = 0.05;  // larger than the first stage's
  EXPECT_THROW(snapPose(cloud, *s.object, s.truth, o), Error);
  o = {};
  o.stages = 0;
  EXPECT_THROW(snapPose(cloud, *s.object, s.truth, o), Error);
  try {
    snapPose(cv::Mat(480, 640, CV_32F, cv::Scalar(1)), *s.object, s.truth);
    ADD_FAILURE() << "a CV_32F cloud was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("CV_32FC3"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace gts
