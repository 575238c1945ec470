#include "gts/detect/physics.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <tuple>

#include <BulletCollision/CollisionShapes/btCompoundShape.h>
#include <BulletCollision/CollisionShapes/btConvexHullShape.h>
#include <BulletCollision/CollisionShapes/btStaticPlaneShape.h>
#include <HACD/hacdHACD.h>
#include <btBulletDynamicsCommon.h>

namespace gts::detect {

namespace {

// Bullet is tuned for bodies of 0.1 to 10 units; the objects on a table are 5 to 20 cm, so the
// world is simulated in decimetres (lengths x 10, accelerations x 10) and converted back.
constexpr double kScale = 10;
constexpr double kMargin = 0.0005 * kScale;  // collision margin: 0.5 mm (Bullet's 4 cm is huge)
// At rest: slower than 5 mm/s and 0.05 rad/s for this many steps in a row (a body let go above
// the table is falling faster than that after one step; one that lands is slow for a step).
constexpr double kRestSpeed = 0.005, kRestTurn = 0.05;
constexpr int kRestSteps = 3;

struct Welded {
  std::vector<Eigen::Vector3d> points;
  std::vector<Eigen::Vector3i> triangles;
};

// Seams duplicate vertices (mesh.h); HACD needs a connected surface.
Welded weld(const Mesh& mesh) {
  Welded w;
  std::map<std::tuple<long, long, long>, int> index;
  std::vector<int> remap(mesh.vertices.size());
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    const Eigen::Vector3f& v = mesh.vertices[i];
    const auto key = std::make_tuple(std::lround(v.x() * 1e5), std::lround(v.y() * 1e5),
                                     std::lround(v.z() * 1e5));
    auto [it, inserted] = index.emplace(key, int(w.points.size()));
    if (inserted) w.points.push_back(v.cast<double>());
    remap[i] = it->second;
  }
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const Eigen::Vector3i r(remap[std::size_t(t[0])], remap[std::size_t(t[1])],
                            remap[std::size_t(t[2])]);
    if (r[0] != r[1] && r[1] != r[2] && r[0] != r[2]) w.triangles.push_back(r);
  }
  return w;
}

std::vector<std::vector<Eigen::Vector3f>> hacd(const Welded& w, double concavity, int minParts) {
  std::vector<HACD::Vec3<HACD::Real>> points;
  std::vector<HACD::Vec3<long>> triangles;
  for (const Eigen::Vector3d& p : w.points)
    points.emplace_back(p.x(), p.y(), p.z());
  for (const Eigen::Vector3i& t : w.triangles)
    triangles.emplace_back(t[0], t[1], t[2]);
  HACD::HACD h;
  h.SetPoints(points.data());
  h.SetNPoints(points.size());
  h.SetTriangles(triangles.data());
  h.SetNTriangles(triangles.size());
  h.SetCompacityWeight(0.1);
  h.SetVolumeWeight(0.0);
  h.SetNClusters(std::size_t(std::max(1, minParts)));
  h.SetNVerticesPerCH(64);
  h.SetConcavity(concavity);
  h.SetAddExtraDistPoints(false);
  h.SetAddNeighboursDistPoints(false);
  h.SetAddFacesPoints(false);
  std::vector<std::vector<Eigen::Vector3f>> hulls;
  if (!h.Compute()) return hulls;
  for (std::size_t c = 0; c < h.GetNClusters(); ++c) {
    std::vector<HACD::Vec3<HACD::Real>> hp(h.GetNPointsCH(c));
    std::vector<HACD::Vec3<long>> ht(h.GetNTrianglesCH(c));
    if (hp.size() < 4 || !h.GetCH(c, hp.data(), ht.data())) continue;
    std::vector<Eigen::Vector3f> hull;
    for (const auto& p : hp)
      hull.emplace_back(float(p.X()), float(p.Y()), float(p.Z()));
    hulls.push_back(std::move(hull));
  }
  return hulls;
}

double signedVolume(const Welded& w) {
  double v = 0;
  for (const Eigen::Vector3i& t : w.triangles)
    v += w.points[std::size_t(t[0])].dot(
        w.points[std::size_t(t[1])].cross(w.points[std::size_t(t[2])]));
  return v / 6;
}

btVector3 bt(const Eigen::Vector3d& v) {
  return btVector3(btScalar(v.x()), btScalar(v.y()), btScalar(v.z()));
}

Eigen::Vector3d eigen(const btVector3& v) {
  return Eigen::Vector3d(v.x(), v.y(), v.z());
}

btTransform bt(const Eigen::Isometry3d& t) {
  const Eigen::Matrix3d r = t.linear();
  btMatrix3x3 m(btScalar(r(0, 0)), btScalar(r(0, 1)), btScalar(r(0, 2)), btScalar(r(1, 0)),
                btScalar(r(1, 1)), btScalar(r(1, 2)), btScalar(r(2, 0)), btScalar(r(2, 1)),
                btScalar(r(2, 2)));
  return btTransform(m, bt(Eigen::Vector3d(t.translation())));
}

Eigen::Isometry3d eigen(const btTransform& t) {
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  const btMatrix3x3& m = t.getBasis();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
      out.linear()(r, c) = m[r][c];
  out.translation() = eigen(t.getOrigin());
  // float rounding leaves the rotation slightly off orthonormal
  out.linear() = Eigen::Quaterniond(out.linear()).normalized().toRotationMatrix();
  return out;
}

}  // namespace

ConvexParts decompose(const Mesh& mesh, const PhysicsParams& params) {
  ConvexParts out;
  if (mesh.empty()) return out;
  const Welded w = weld(mesh);
  const Eigen::Vector3f lo = mesh.minCorner(), hi = mesh.maxCorner();
  out.centre = (lo + hi) / 2;
  const double box = double((hi - lo).prod());
  const double volume = std::abs(signedVolume(w));
  // An open or inconsistently wound mesh has no meaningful enclosed volume: take its bounds'.
  out.volume = volume > 0.01 * box ? volume : box;
  const double size = double((hi - lo).maxCoeff());
  if (w.triangles.size() >= 4 && size > 0) {
    // HACD measures concavity in its normalised frame, 1000 units across the mesh's largest side.
    const double concavity = params.concavity / size * 1000;
    out.hulls = hacd(w, concavity, 1);
    if (int(out.hulls.size()) > params.maxParts) out.hulls = hacd(w, 1e9, params.maxParts);
  }
  if (out.hulls.empty()) {
    std::vector<Eigen::Vector3f> all;
    for (const Eigen::Vector3d& p : w.points)
      all.push_back(p.cast<float>());
    out.hulls.push_back(std::move(all));
  }
  return out;
}

std::vector<Eigen::Isometry3d> settle(const std::vector<PhysicsBody>& bodies,
                                      const std::optional<Eigen::Vector4d>& plane,
                                      const PhysicsParams& params) {
  std::vector<Eigen::Isometry3d> out;
  for (const PhysicsBody& b : bodies)
    out.push_back(b.pose);
  if (bodies.empty()) return out;

  // Bullet's default pools (4,096 manifolds and algorithms) cost more to allocate than a handful
  // of bodies take to simulate; what outgrows these falls back to the heap.
  btDefaultCollisionConstructionInfo pools;
  pools.m_defaultMaxPersistentManifoldPoolSize = 64;
  pools.m_defaultMaxCollisionAlgorithmPoolSize = 64;
  btDefaultCollisionConfiguration config(pools);
  btCollisionDispatcher dispatcher(&config);
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  btDiscreteDynamicsWorld world(&dispatcher, &broadphase, &solver, &config);
  // Split impulses push intersecting bodies apart without giving them the velocity to fly off.
  world.getSolverInfo().m_splitImpulse = 1;
  world.getSolverInfo().m_numIterations = 10;

  // Up: the plane's normal on the camera's side (the camera, at the origin, looks at the table).
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  std::unique_ptr<btStaticPlaneShape> groundShape;
  std::unique_ptr<btRigidBody> ground;
  if (plane) {
    const double norm = plane->head<3>().norm();
    const double sign = (*plane)[3] >= 0 ? 1 : -1;
    up = sign * plane->head<3>() / norm;
    const double offset = -sign * (*plane)[3] / norm;  // up . p = offset on the plane
    groundShape = std::make_unique<btStaticPlaneShape>(bt(up), btScalar(offset * kScale));
    groundShape->setMargin(btScalar(kMargin));
    ground = std::make_unique<btRigidBody>(0, nullptr, groundShape.get());
    ground->setFriction(btScalar(params.friction));
    world.addRigidBody(ground.get());
    world.setGravity(bt(-up * params.gravity * kScale));
  } else {
    world.setGravity(btVector3(0, 0, 0));
  }

  struct Simulated {
    std::vector<std::unique_ptr<btConvexHullShape>> hulls;
    std::unique_ptr<btCompoundShape> compound;
    std::unique_ptr<btDefaultMotionState> motion;
    std::unique_ptr<btRigidBody> body;
    std::vector<std::unique_ptr<btPoint2PointConstraint>> anchors;
    Eigen::Isometry3d modelInBody = Eigen::Isometry3d::Identity();
  };
  std::vector<Simulated> sim(bodies.size());
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    const PhysicsBody& b = bodies[i];
    Simulated& s = sim[i];
    // The centre of mass: the bounds' centre, lowered towards the object's lowest point.
    const Eigen::Vector3d centre = b.pose * b.parts->centre.cast<double>();
    double lowest = up.dot(centre);
    for (const auto& hull : b.parts->hulls)
      for (const Eigen::Vector3f& v : hull)
        lowest = std::min(lowest, up.dot(b.pose * v.cast<double>()));
    const Eigen::Vector3d com = centre - up * params.comLowering * (up.dot(centre) - lowest);
    Eigen::Isometry3d bodyPose = Eigen::Isometry3d::Identity();
    bodyPose.linear() = b.pose.linear();
    bodyPose.translation() = com;
    s.modelInBody = bodyPose.inverse() * b.pose;

    s.compound = std::make_unique<btCompoundShape>();
    for (const auto& hull : b.parts->hulls) {
      auto shape = std::make_unique<btConvexHullShape>();
      for (const Eigen::Vector3f& v : hull)
        shape->addPoint(bt(Eigen::Vector3d(s.modelInBody * v.cast<double>() * kScale)), false);
      shape->recalcLocalAabb();
      shape->setMargin(btScalar(kMargin));
      s.compound->addChildShape(btTransform::getIdentity(), shape.get());
      s.hulls.push_back(std::move(shape));
    }
    const double mass = std::max(1e-3, b.parts->volume * 1000);  // kg, at the density of water
    btVector3 inertia(0, 0, 0);
    s.compound->calculateLocalInertia(btScalar(mass), inertia);
    btTransform start = bt(bodyPose);
    start.setOrigin(start.getOrigin() * btScalar(kScale));
    s.motion = std::make_unique<btDefaultMotionState>(start);
    btRigidBody::btRigidBodyConstructionInfo info(btScalar(mass), s.motion.get(), s.compound.get(),
                                                  inertia);
    info.m_friction = btScalar(params.friction);
    info.m_restitution = 0;
    info.m_linearDamping = 0.1f;
    info.m_angularDamping = 0.3f;
    s.body = std::make_unique<btRigidBody>(info);
    s.body->setActivationState(DISABLE_DEACTIVATION);
    world.addRigidBody(s.body.get());

    // The most confident anchors, each clamped to its share of the object's weight.
    std::vector<const Anchor*> order;
    for (const Anchor& a : b.anchors)
      order.push_back(&a);
    std::stable_sort(order.begin(), order.end(), [](const Anchor* x, const Anchor* y) {
      return x->confidence > y->confidence;
    });
    if (int(order.size()) > params.anchors) order.resize(std::size_t(params.anchors));
    // Without a table there is no gravity; the anchors' forces still scale with standard weight.
    const double weight = mass * (plane ? params.gravity : 9.81) * kScale;
    for (const Anchor* a : order) {
      if (a->confidence <= 0) continue;
      const Eigen::Vector3d inBody = s.modelInBody * a->model * kScale;
      auto c = std::make_unique<btPoint2PointConstraint>(*s.body, bt(inBody));
      c->setPivotB(bt(Eigen::Vector3d(a->scene * kScale)));
      // The solver works in impulses: force x time step.
      const double force = std::clamp(a->confidence, 0.0, 1.0) * params.anchorForce * weight;
      c->m_setting.m_impulseClamp = btScalar(force * params.timeStep);
      c->m_setting.m_tau = 0.3f;
      world.addConstraint(c.get(), true);
      s.anchors.push_back(std::move(c));
    }
  }

  // Until the time is up or every body is at rest: a hypothesis already resting on the table and
  // on its correspondences stops after a few steps.
  const auto atRest = [&] {
    for (const Simulated& s : sim)
      if (s.body->getLinearVelocity().length() > btScalar(kRestSpeed * kScale) ||
          s.body->getAngularVelocity().length() > btScalar(kRestTurn))
        return false;
    return true;
  };
  for (int step = 0, resting = 0; step < params.steps && resting < kRestSteps; ++step) {
    world.stepSimulation(btScalar(params.timeStep), 0, btScalar(params.timeStep));
    resting = atRest() ? resting + 1 : 0;
  }

  for (std::size_t i = 0; i < bodies.size(); ++i) {
    btTransform t = sim[i].body->getWorldTransform();
    t.setOrigin(t.getOrigin() / btScalar(kScale));
    out[i] = eigen(t) * sim[i].modelInBody;
    for (auto& c : sim[i].anchors)
      world.removeConstraint(c.get());
    world.removeRigidBody(sim[i].body.get());
  }
  if (ground) world.removeRigidBody(ground.get());
  return out;
}

}  // namespace gts::detect
