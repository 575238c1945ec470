#pragma once
// Constrained physics for the global verification, as in "pose verification by MCTS with
// constrained physics" (section III-B.4): the hypotheses of a candidate solution are rigid bodies
// (a convex decomposition of each mesh) falling onto the table plane the segmentation found, each
// held by soft point constraints to its most confident correspondences, every one of which can
// pull with a force at most proportional to its confidence. A short simulation makes the poses
// physically plausible (resting on the table, not intersecting) without letting them drift far
// from what the sensor saw. Bullet is confined to physics.cpp.
#include <Eigen/Geometry>
#include <optional>
#include <vector>

#include "gts/dataset/mesh.h"

namespace gts::detect {

struct PhysicsParams {
  double gravity = 9.81;  // m/s^2, towards the table (away from the camera's side of it)
  double timeStep = 1.0 / 120.0;
  int steps = 24;  // 0.2 s: enough for a 1 cm fall (45 ms) and the contacts to come to rest
  // The centre of mass is moved this fraction of the way from the object's centre to its lowest
  // point (towards the table), as the paper does against unknown mass distributions.
  double comLowering = 0.5;
  int anchors = 12;  // the most confident correspondences used as constraints (the paper: 100)
  // A hypothesis's correspondences its pose explains within this are its anchors (confidence 1
  // at no residual, 0 at the tolerance): RANSAC's inlier distance.
  double anchorTolerance = 0.01;
  // Maximum force of an anchor of confidence 1, in multiples of the object's weight.
  double anchorForce = 0.25;
  double friction = 0.8;
  // Convex decomposition: the concavity (metres) a part may keep; at most this many parts.
  double concavity = 0.004;
  int maxParts = 8;
};

// A mesh as the simulation sees it: its convex parts (vertices in the mesh frame), its volume
// and the centre of its bounds.
struct ConvexParts {
  std::vector<std::vector<Eigen::Vector3f>> hulls;
  double volume = 0;  // m^3 (of the closed mesh; of the bounds when it is not closed)
  Eigen::Vector3f centre = Eigen::Vector3f::Zero();
  bool empty() const { return hulls.empty(); }
};

// Bullet's HACD on the mesh with its seam vertices welded; one hull of the whole mesh when the
// decomposition fails or finds a single part. Empty for an empty mesh.
ConvexParts decompose(const Mesh& mesh, const PhysicsParams& params = {});

// A correspondence the simulation keeps an object near: `model` (object frame) pulled towards
// `scene` (camera frame) with a force at most confidence x anchorForce x weight.
struct Anchor {
  Eigen::Vector3d model = Eigen::Vector3d::Zero();
  Eigen::Vector3d scene = Eigen::Vector3d::Zero();
  double confidence = 1;  // in [0, 1]
};

struct PhysicsBody {
  const ConvexParts* parts = nullptr;                      // not owned; must not be empty
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  // model -> camera
  std::vector<Anchor> anchors;                             // the most confident are used
};

// Settles `bodies` together and returns their poses afterwards (model -> camera, same order).
// `plane` (n.p + d = 0 in the camera frame) is the static table, gravity pointing into it away
// from the camera; without one there is neither table nor gravity and only intersections are
// resolved. Deterministic; thread-safe (each call has its own world).
std::vector<Eigen::Isometry3d> settle(const std::vector<PhysicsBody>& bodies,
                                      const std::optional<Eigen::Vector4d>& plane,
                                      const PhysicsParams& params = {});

}  // namespace gts::detect
