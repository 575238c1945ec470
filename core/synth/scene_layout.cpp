#include "gts/synth/scene_layout.h"

#include <algorithm>
#include <cmath>

#include "gts/synth/camera_poses.h"

namespace gts::synth {

namespace {

constexpr double kPi = 3.14159265358979323846;

Eigen::Vector2d axisOf(double yaw, int k) {
  return k == 0 ? Eigen::Vector2d(std::cos(yaw), std::sin(yaw))
                : Eigen::Vector2d(-std::sin(yaw), std::cos(yaw));
}

bool circleRect(const Footprint& c, const Footprint& r, double margin) {
  const Eigen::Vector2d d = c.centre - r.centre;
  const Eigen::Vector2d local(d.dot(axisOf(r.yaw, 0)), d.dot(axisOf(r.yaw, 1)));
  const Eigen::Vector2d nearest(std::clamp(local.x(), -r.halfX, r.halfX),
                                std::clamp(local.y(), -r.halfY, r.halfY));
  return (local - nearest).norm() < c.radius + margin;
}

// Radius of the circle around a footprint.
double outerRadius(const Footprint& f) {
  return f.radius > 0 ? f.radius : std::hypot(f.halfX, f.halfY);
}

Eigen::Isometry3d onTable(const Eigen::Isometry3d& rest, const Eigen::Vector2d& xy, double yaw) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  t.translation() = Eigen::Vector3d(xy.x(), xy.y(), 0);
  return t * rest;
}

Eigen::Vector2d inDisk(Rng& rng, double radius) {
  // Uniform over the disk: sqrt of a uniform radius fraction.
  const double r = radius * std::sqrt(rng.uniform()), a = rng.uniform(0, 2 * kPi);
  return {r * std::cos(a), r * std::sin(a)};
}

bool isOccluder(const ObjectSpec& o) {
  return o.kind == ObjectKind::Box && o.height >= 0.15 && o.width >= 0.12;
}
// Small enough to vanish right behind `occ` when both stand upright, the occluder's widest face
// towards the camera.
bool hidesBehind(const ObjectSpec& o, const ObjectSpec& occ) {
  return !o.imposter && o.height <= 0.5 * occ.height &&
         std::hypot(o.width, o.isLathe() ? 0.0 : o.depth) <= 0.6 * occ.width;
}

}  // namespace

bool footprintsOverlap(const Footprint& a, const Footprint& b, double margin) {
  if (a.radius > 0 && b.radius > 0)
    return (a.centre - b.centre).norm() < a.radius + b.radius + margin;
  if (a.radius > 0) return circleRect(a, b, margin);
  if (b.radius > 0) return circleRect(b, a, margin);
  // Separating axis test of two oriented rectangles.
  const Eigen::Vector2d d = b.centre - a.centre;
  for (int k = 0; k < 4; ++k) {
    const Eigen::Vector2d n = axisOf(k < 2 ? a.yaw : b.yaw, k % 2);
    const double ra =
        a.halfX * std::fabs(axisOf(a.yaw, 0).dot(n)) + a.halfY * std::fabs(axisOf(a.yaw, 1).dot(n));
    const double rb =
        b.halfX * std::fabs(axisOf(b.yaw, 0).dot(n)) + b.halfY * std::fabs(axisOf(b.yaw, 1).dot(n));
    if (std::fabs(d.dot(n)) >= ra + rb + margin) return false;
  }
  return true;
}

Eigen::Isometry3d restingPose(const ObjectSpec& o, int stance, Footprint& fp) {
  Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
  if (stance == 1)
    r = Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();  // -y face down
  if (stance == 2 && o.kind == ObjectKind::Box)
    r = Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitY()).toRotationMatrix();  // +x face down
  // Centre the rotated bounds over the origin and lift them onto z = 0.
  const Eigen::AlignedBox3d b = o.bounds();
  Eigen::AlignedBox3d rb;
  for (int c = 0; c < 8; ++c)
    rb.extend(r * b.corner(static_cast<Eigen::AlignedBox3d::CornerType>(c)));
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = r;
  pose.translation() = Eigen::Vector3d(-rb.center().x(), -rb.center().y(), -rb.min().z());
  fp = Footprint();
  if (o.isLathe() && stance == 0) {
    fp.radius = o.radius();
  } else {
    fp.halfX = 0.5 * rb.sizes().x();
    fp.halfY = 0.5 * rb.sizes().y();
  }
  return pose;
}

int viewCountFor(const SynthOptions& options, Rng& rng) {
  const int v = std::max(1, options.viewsPerScene);
  // With few views (the test presets) every scene gets all of them, so view counts are exact.
  if (v < 8) return v;
  return rng.uniformInt(static_cast<int>(std::ceil(0.6 * v)), v);
}

SceneLayout layoutScene(const SynthOptions& options, const std::vector<ObjectSpec>& catalogue,
                        int sceneIndex) {
  Rng rng(mixSeed(options.seed, tag(Stream::Scene), static_cast<std::uint64_t>(sceneIndex)));
  SceneLayout L;
  L.sceneId = sceneIndex + 1;
  L.name = "synth";  // the TUW writer names the folder T_NN_synth
  L.tableSeed = rng.next();
  const int nViews = viewCountFor(options, rng);

  // The camera path first (eyes only): the deliberate occlusions are set up along its rays.
  std::vector<Eigen::Vector3d> eyes;
  const double a0 = rng.uniform(0, 2 * kPi), step = 2 * kPi / nViews;
  for (int v = 0; v < nViews; ++v) {
    const double az = a0 + step * (v + rng.uniform(-0.2, 0.2));
    const double dist = rng.uniform(0.75, 1.2), height = rng.uniform(0.3, 0.6);
    const double hr = std::sqrt(dist * dist - height * height);
    eyes.emplace_back(hr * std::cos(az), hr * std::sin(az), height);
  }

  // Which objects: distinct training objects, sometimes a second instance, and imposters.
  const int nTrain = options.objects, nImp = options.imposters;
  const int lo = std::max(1, options.minObjectsPerScene);
  const int count = rng.uniformInt(lo, std::max(lo, options.maxObjectsPerScene));
  std::vector<int> order(nTrain);
  for (int i = 0; i < nTrain; ++i)
    order[i] = i;
  rng.shuffle(order);
  std::vector<int> chosen(order.begin(), order.begin() + std::min(count, nTrain));
  while (static_cast<int>(chosen.size()) < count && nTrain > 0)
    chosen.push_back(rng.uniformInt(0, nTrain - 1));
  if (chosen.size() >= 3 && rng.chance(0.3)) chosen.back() = chosen.front();  // a duplicate: K = 1
  if (nImp > 0) {
    std::vector<int> imps(nImp);
    for (int j = 0; j < nImp; ++j)
      imps[j] = nTrain + j;
    rng.shuffle(imps);
    const int k = rng.uniformInt(1, std::min(2, nImp));
    chosen.insert(chosen.end(), imps.begin(), imps.begin() + k);
  }

  // A tall box with a small training object right behind it along one view's ray: the small
  // one is fully hidden in that view (and often its neighbours). Swap suitable objects in when
  // the draw has none.
  int occ = -1, hid = -1;
  for (int c : chosen)
    if (occ < 0 && isOccluder(catalogue[c])) occ = c;
  if (occ < 0) {
    for (int i = 0; i < static_cast<int>(catalogue.size()) && occ < 0; ++i)
      if (isOccluder(catalogue[i]) && !catalogue[i].imposter) occ = i;
    if (occ >= 0 && !chosen.empty()) chosen[0] = occ;
  }
  if (occ >= 0) {
    for (int c : chosen)
      if (hid < 0 && c != occ && hidesBehind(catalogue[c], catalogue[occ])) hid = c;
    if (hid < 0) {
      std::vector<int> cands;
      for (int i = 0; i < nTrain; ++i)
        if (i != occ && hidesBehind(catalogue[i], catalogue[occ])) cands.push_back(i);
      if (!cands.empty()) {
        hid = rng.pick(cands);
        if (chosen.size() >= 2 && chosen[1] != occ) {
          chosen[1] = hid;
        } else {
          chosen.push_back(hid);
        }
      }
    }
  }

  std::vector<Footprint> placed;
  auto place = [&](int obj, const Eigen::Isometry3d& modelToScene, const Footprint& fp,
                   bool hidden) {
    Placement p;
    p.object = obj;
    p.modelToScene = modelToScene;
    p.hiddenBehind = hidden;
    L.placements.push_back(p);
    placed.push_back(fp);
  };
  const double margin = 0.005;
  std::vector<bool> done(chosen.size(), false);
  if (occ >= 0 && hid >= 0) {
    const Eigen::Vector3d eye = eyes[rng.uniformInt(0, nViews - 1)];
    Footprint fo, fh;
    const Eigen::Isometry3d ro = restingPose(catalogue[occ], 0, fo);
    const Eigen::Isometry3d rh = restingPose(catalogue[hid], 0, fh);
    const Eigen::Vector2d to = inDisk(rng, 0.06);
    const Eigen::Vector2d u = (to - eye.head<2>()).normalized();  // away from the camera
    // Turn the occluder's front (-y) towards the camera: R(yaw) * (0, 1) = u.
    const double yaw = std::atan2(-u.x(), u.y());
    fo.centre = to, fo.yaw = yaw;
    const double hYaw = rng.uniform(0, 2 * kPi);
    fh.centre = to + u * (0.5 * catalogue[occ].depth + outerRadius(fh) + 0.012);
    fh.yaw = hYaw;
    place(occ, onTable(ro, to, yaw), fo, false);
    place(hid, onTable(rh, fh.centre, hYaw), fh, true);
    done[std::find(chosen.begin(), chosen.end(), occ) - chosen.begin()] = true;
    done[std::find(chosen.begin(), chosen.end(), hid) - chosen.begin()] = true;
  }
  const double radius = 0.12 + 0.015 * static_cast<double>(chosen.size());
  for (std::size_t c = 0; c < chosen.size(); ++c) {
    if (done[c]) continue;
    const ObjectSpec& o = catalogue[chosen[c]];
    // Boxes mostly stand upright, sometimes lie on a face; cans sometimes lie; bottles stand.
    int stance = 0;
    if (o.kind == ObjectKind::Box && rng.chance(0.35)) stance = rng.uniformInt(1, 2);
    if (o.kind == ObjectKind::Can && rng.chance(0.25)) stance = 1;
    Footprint fp;
    const Eigen::Isometry3d rest = restingPose(o, stance, fp);
    for (int attempt = 0; attempt < 300; ++attempt) {
      // A crowded table grows the area slowly rather than dropping the object.
      fp.centre = inDisk(rng, std::min(0.35, radius * (1.0 + attempt / 150.0)));
      fp.yaw = rng.uniform(0, 2 * kPi);
      bool free = true;
      for (const auto& other : placed)
        free = free && !footprintsOverlap(fp, other, margin);
      if (free) {
        place(chosen[c], onTable(rest, fp.centre, fp.yaw), fp, false);
        break;
      }
    }
  }
  // K: the k-th instance of each training object, in placement order.
  for (std::size_t i = 0; i < L.placements.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (L.placements[j].object == L.placements[i].object) ++L.placements[i].instanceIndex;

  // Light from above at a random side; a little exposure variation between scenes.
  const double la = rng.uniform(0, 2 * kPi), le = rng.uniform(40, 75) * kPi / 180;
  L.lightDirection =
      Eigen::Vector3d(std::cos(le) * std::cos(la), std::cos(le) * std::sin(la), std::sin(le));
  L.exposure = rng.uniform(0.9, 1.1);

  // Every camera looks at the objects' centre.
  Eigen::Vector3d target = Eigen::Vector3d::Zero();
  for (const auto& p : L.placements) {
    target += p.modelToScene * catalogue[p.object].bounds().center();
  }
  if (!L.placements.empty()) target /= static_cast<double>(L.placements.size());
  for (const auto& eye : eyes)
    L.cameraToScene.push_back(lookAt(eye, target, rng.uniform(-0.05, 0.05)));
  return L;
}

}  // namespace gts::synth
