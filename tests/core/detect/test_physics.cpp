// Constrained physics: an object floating above the table settles onto it, two intersecting boxes
// are pushed apart while their constraints keep them near their correspondences, no table means
// no gravity, and concave meshes decompose into several convex parts.
#include <gtest/gtest.h>

#include <cmath>

#include "gts/detect/physics.h"
#include "gts/synth/meshes.h"

namespace gts::detect {
namespace {

constexpr double kSide = 0.06, kHeight = 0.10;

// The table is z = 0 of a world frame; the camera looks down at it from 0.8 m, 40 degrees off
// the vertical, as the datasets' tabletop views do. Poses go to the camera frame.
struct TableScene {
  Eigen::Isometry3d cameraFromWorld;
  Eigen::Vector4d plane;  // in the camera frame
  TableScene() {
    Eigen::Isometry3d worldFromCamera = Eigen::Isometry3d::Identity();
    const Eigen::Vector3d eye(0, -0.8 * std::sin(0.7), 0.8 * std::cos(0.7));
    const Eigen::Vector3d z = (-eye).normalized();  // the optical axis, towards the table
    const Eigen::Vector3d x = Eigen::Vector3d::UnitX();
    worldFromCamera.linear() << x, z.cross(x), z;
    worldFromCamera.translation() = eye;
    cameraFromWorld = worldFromCamera.inverse();
    const Eigen::Vector3d n = cameraFromWorld.linear() * Eigen::Vector3d::UnitZ();
    plane << n, -n.dot(cameraFromWorld.translation());
  }
  Eigen::Isometry3d place(double x, double y, double z, double yaw = 0) const {
    Eigen::Isometry3d w = Eigen::Isometry3d::Identity();
    w.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    w.translation() = Eigen::Vector3d(x, y, z);
    return cameraFromWorld * w;
  }
  Eigen::Vector3d world(const Eigen::Isometry3d& cameraPose, const Eigen::Vector3d& model) const {
    return cameraFromWorld.inverse() * (cameraPose * model);
  }
};

Mesh box() {
  return synth::makeBoxMesh(kSide, kSide, kHeight, synth::boxAtlas(kSide, kSide));
}

// Points of the box's visible surface (top and the side facing the camera), as correspondences
// that put the box at `truth`.
std::vector<Anchor> anchorsAt(const Eigen::Isometry3d& truth) {
  std::vector<Anchor> out;
  for (double u : {-0.4, 0.0, 0.4})
    for (double v : {-0.4, 0.0, 0.4}) {
      const Eigen::Vector3d top(u * kSide, v * kSide, kHeight);
      const Eigen::Vector3d side(u * kSide, -kSide / 2, (v + 0.5) * kHeight);
      out.push_back({top, truth * top, 1.0});
      out.push_back({side, truth * side, 0.8});
    }
  return out;
}

double rotationDegrees(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle() * 180 / M_PI;
}

TEST(Physics, AnObjectFloatingAboveTheTableSettlesOntoIt) {
  const TableScene scene;
  const ConvexParts parts = decompose(box());
  ASSERT_EQ(parts.hulls.size(), 1u);  // a box is convex
  EXPECT_NEAR(parts.volume, kSide * kSide * kHeight, 1e-6);
  const Eigen::Isometry3d floating = scene.place(0.02, 0.01, 0.01, 0.3);
  for (const Eigen::Vector4d& plane : {scene.plane, Eigen::Vector4d(-scene.plane)}) {
    const auto settled = settle({{&parts, floating, {}}}, plane);
    ASSERT_EQ(settled.size(), 1u);
    const Eigen::Vector3d origin = scene.world(settled[0], Eigen::Vector3d::Zero());
    EXPECT_NEAR(origin.z(), 0.0, 0.0015);  // the bottom on the table (within the margins)
    EXPECT_NEAR(origin.x(), 0.02, 0.003);
    EXPECT_NEAR(origin.y(), 0.01, 0.003);
    EXPECT_LT(rotationDegrees(settled[0], floating), 2.0);
  }
  // Anchored where the sensor saw it (on the table), it settles there too.
  const Eigen::Isometry3d truth = scene.place(0.02, 0.01, 0.0, 0.3);
  const auto anchored = settle({{&parts, floating, anchorsAt(truth)}}, scene.plane);
  EXPECT_LT((anchored[0].translation() - truth.translation()).norm(), 0.002);
  EXPECT_LT(rotationDegrees(anchored[0], truth), 2.0);
}

TEST(Physics, TwoIntersectingBoxesArePushedApartAndStayNearTheirCorrespondences) {
  const TableScene scene;
  const ConvexParts parts = decompose(box());
  // Seen side by side 2 mm apart; hypothesised 1 cm into each other.
  const Eigen::Isometry3d leftTruth = scene.place(-0.031, 0, 0),
                          rightTruth = scene.place(0.031, 0, 0);
  const Eigen::Isometry3d left = scene.place(-0.025, 0, 0.001),
                          right = scene.place(0.025, 0, 0.001);
  const auto gap = [&](const std::vector<Eigen::Isometry3d>& s) {
    return scene.world(s[1], Eigen::Vector3d::Zero()).x() -
           scene.world(s[0], Eigen::Vector3d::Zero()).x() - kSide;
  };
  const auto furthest = [&](const std::vector<Eigen::Isometry3d>& s,
                            const std::vector<std::vector<Anchor>>& anchors) {
    double worst = 0;
    for (std::size_t i = 0; i < s.size(); ++i)
      for (const Anchor& a : anchors[i])
        worst = std::max(worst, (s[i] * a.model - a.scene).norm());
    return worst;
  };
  {
    const std::vector<std::vector<Anchor>> anchors{anchorsAt(leftTruth), anchorsAt(rightTruth)};
    const auto s = settle({{&parts, left, anchors[0]}, {&parts, right, anchors[1]}}, scene.plane);
    EXPECT_GT(gap(s), -0.0005);  // no longer intersecting (within the collision margins)
    EXPECT_LT(furthest(s, anchors), 0.003);
    for (const auto& pose : s)
      EXPECT_NEAR(scene.world(pose, Eigen::Vector3d::Zero()).z(), 0, 0.0015);
  }
  {
    // Correspondences that agree with the intersecting hypotheses: the contacts win over the
    // constraints, which keep the boxes from flying apart.
    const std::vector<std::vector<Anchor>> anchors{anchorsAt(left), anchorsAt(right)};
    const auto s = settle({{&parts, left, anchors[0]}, {&parts, right, anchors[1]}}, scene.plane);
    EXPECT_GT(gap(s), -0.0005);
    EXPECT_LT(furthest(s, anchors), 0.007);
    // and the same input settles the same way
    const auto again =
        settle({{&parts, left, anchors[0]}, {&parts, right, anchors[1]}}, scene.plane);
    for (std::size_t i = 0; i < s.size(); ++i)
      EXPECT_TRUE(s[i].isApprox(again[i], 0));
  }
}

TEST(Physics, WithoutATableThereIsNoGravity) {
  const TableScene scene;
  const ConvexParts parts = decompose(box());
  const Eigen::Isometry3d floating = scene.place(0, 0, 0.05);
  const auto s = settle({{&parts, floating, {}}}, std::nullopt);
  EXPECT_LT((s[0].translation() - floating.translation()).norm(), 1e-4);
}

TEST(Physics, ConcaveMeshesDecomposeIntoConvexParts) {
  const Mesh bottle = synth::makeLatheMesh(synth::bottleProfile(0.035, 0.25, 0.012, 0.15, 0.2), 24,
                                           synth::latheAtlas());
  const ConvexParts parts = decompose(bottle);
  EXPECT_GE(parts.hulls.size(), 2u);
  EXPECT_LE(parts.hulls.size(), std::size_t(PhysicsParams{}.maxParts));
  const Eigen::Vector3f lo = bottle.minCorner(), hi = bottle.maxCorner();
  EXPECT_LT(parts.volume, double((hi - lo).prod()));
  EXPECT_GT(parts.volume, 0.5 * M_PI * 0.035 * 0.035 * 0.15);
  for (const auto& hull : parts.hulls)
    for (const Eigen::Vector3f& v : hull) {
      EXPECT_TRUE((v.array() >= lo.array() - 1e-4f).all());
      EXPECT_TRUE((v.array() <= hi.array() + 1e-4f).all());
    }
  EXPECT_TRUE(decompose(Mesh{}).empty());
}

}  // namespace
}  // namespace gts::detect
