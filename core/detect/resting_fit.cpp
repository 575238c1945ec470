#include "gts/detect/resting_fit.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>

namespace gts::detect {

namespace {

constexpr double kPi = 3.14159265358979323846;

struct Box {
  Eigen::Vector3d centre, half;
};

// The model cloud's box, from SiftIndex::faceLows: face 2a is axis a's low end, face 2a + 1 the
// high end (negated).
Box boxOf(const std::array<double, 6>& lows) {
  const Eigen::Vector3d lo(lows[0], lows[2], lows[4]), hi(-lows[1], -lows[3], -lows[5]);
  return {0.5 * (lo + hi), 0.5 * (hi - lo)};
}

}  // namespace

std::vector<Eigen::Vector3f> restingFitSample(const std::vector<Eigen::Vector3f>& points,
                                              int count) {
  const std::size_t step =
      std::max<std::size_t>(1, points.size() / std::size_t(std::max(1, count)));
  std::vector<Eigen::Vector3f> out;
  for (std::size_t i = 0; i < points.size(); i += step)
    out.push_back(points[i]);
  return out;
}

RestingFit judgeFit(const DetectionView& view, const ModelSet& models, const RefineIndex& refine,
                    int object, const Eigen::Isometry3d& pose,
                    const std::vector<Eigen::Vector3f>& points, const RestingFitParams& params) {
  RestingFit fit;
  fit.object = object;
  fit.pose = pose;
  if (points.empty()) return fit;
  const std::vector<char> near = refine.nearModel(object, pose, points, params.radius);
  fit.explained = double(std::count(near.begin(), near.end(), 1)) / double(points.size());
  // The model's nearest point per pixel (a z-buffer of its cloud): the sensor should see that
  // point or something in front of it, never something well behind it.
  std::unordered_map<int, float> front;
  const int w = view.cloud.cols, h = view.cloud.rows;
  for (const Eigen::Vector3f& m : models.objects[std::size_t(object)].cloud) {
    const Eigen::Vector3d p = pose * m.cast<double>();
    if (!(p.z() > 0)) continue;
    const Eigen::Vector2d uv = view.camera.project(p);
    const int u = int(std::lround(uv.x())), v = int(std::lround(uv.y()));
    if (u < 0 || v < 0 || u >= w || v >= h) continue;
    auto [at, fresh] = front.emplace(v * w + u, float(p.z()));
    if (!fresh) at->second = std::min(at->second, float(p.z()));
  }
  int through = 0;
  for (const auto& [px, z] : front) {
    const float seen = view.cloud.at<cv::Vec3f>(px / w, px % w)[2];
    through += std::isfinite(seen) && seen > z + float(params.throughDepth);
  }
  fit.seenThrough = front.empty() ? 1.0 : double(through) / double(front.size());
  return fit;
}

std::vector<Eigen::Isometry3d> boxTwins(const Eigen::Isometry3d& pose,
                                        const std::array<double, 6>& lows,
                                        const std::array<bool, 3>& round, const Eigen::Vector3d& up,
                                        int roundTurns, double square) {
  const Box box = boxOf(lows);
  // A turn `turn` (model frame) about the box's centre: pose * (centre) turn (-centre).
  auto about = [&](const Eigen::Matrix3d& turn) {
    Eigen::Isometry3d twin = pose;
    twin.linear() = pose.linear() * turn;
    twin.translation() = pose * box.centre - twin.linear() * box.centre;
    return twin;
  };
  // Half round about each axis: upside down, or turned half round about the upright one.
  std::vector<Eigen::Matrix3d> turns{Eigen::Matrix3d::Identity()};
  for (int a = 0; a < 3; ++a) {
    Eigen::Vector3d flip = -Eigen::Vector3d::Ones();
    flip[a] = 1;
    turns.push_back(flip.asDiagonal());
  }
  auto withTurnsAbout = [&](int axis, int steps) {
    for (std::size_t i = 0, n = turns.size(); i < n; ++i)
      for (int k = 1; k < steps; ++k)
        turns.push_back(
            Eigen::AngleAxisd(2 * kPi * k / steps, Eigen::Vector3d::Unit(axis)).toRotationMatrix() *
            turns[i]);
  };
  // The model axis most nearly upright, and whether the box is square across it: then its
  // quarter turns too.
  int upright = 0;
  for (int a = 1; a < 3; ++a)
    if (std::fabs(pose.linear().col(a).dot(up)) > std::fabs(pose.linear().col(upright).dot(up)))
      upright = a;
  const double u = box.half[(upright + 1) % 3], v = box.half[(upright + 2) % 3];
  // A round object (a can, standing or lying) looks alike to the shape at every turn about its
  // axis, and keeps resting on the plane at each: every 360 / roundTurns degrees. One axis only
  // (the upright one first): a model round about all three, a ball, would otherwise multiply
  // its turns to thousands, each judged.
  int roundAxis = -1;
  for (const int a : {upright, (upright + 1) % 3, (upright + 2) % 3})
    if (roundAxis < 0 && roundTurns >= 2 && round[std::size_t(a)]) roundAxis = a;
  if (std::fabs(u - v) <= square * std::max(u, v) && roundAxis != upright)
    withTurnsAbout(upright, 4);
  if (roundAxis >= 0) withTurnsAbout(roundAxis, roundTurns);
  // Each turn once (a half turn about the axis is among its steps too).
  std::vector<Eigen::Matrix3d> distinct;
  for (const Eigen::Matrix3d& t : turns)
    if (std::none_of(distinct.begin(), distinct.end(), [&](const Eigen::Matrix3d& d) {
          return Eigen::AngleAxisd(d.transpose() * t).angle() < 1e-3;
        }))
      distinct.push_back(t);
  turns = std::move(distinct);
  std::vector<Eigen::Isometry3d> out;
  for (const Eigen::Matrix3d& t : turns)
    out.push_back(about(t));
  return out;
}

RestingFit turnedByAppearance(const RestingFit& fit, const DetectionView& view,
                              const std::vector<Eigen::Vector3f>& points, const SiftIndex& index,
                              const RefineIndex& refine, const Eigen::Vector3d& up,
                              const RestingFitParams& params,
                              const std::function<double(const Eigen::Isometry3d&)>& appearance,
                              double mustBeat) {
  if (!params.twins) return fit;
  const std::vector<Eigen::Isometry3d> poses = boxTwins(
      fit.pose, index.faceLows(fit.object), index.roundAxes(fit.object), up, params.roundTurns);
  // The shape first, for every twin: appearance costs more (a can has 23 twins), and it is
  // asked only when some pose could still be kept.
  std::vector<RestingFit> twins;
  bool anyAbove = fit.score() > mustBeat;
  for (std::size_t i = 1; i < poses.size(); ++i) {
    const RestingFit twin =
        judgeFit(view, index.models(), refine, fit.object, poses[i], points, params);
    if (twin.score() < fit.score() - params.twinMargin || twin.explained < params.minExplained ||
        twin.seenThrough > params.maxSeenThrough)
      continue;
    anyAbove = anyAbove || twin.score() > mustBeat;
    twins.push_back(twin);
  }
  if (twins.empty() || !anyAbove) return fit;
  RestingFit best = fit;
  double bestLook = appearance(fit.pose);
  for (const RestingFit& twin : twins) {
    const double look = appearance(twin.pose);
    if (look > bestLook) best = twin, bestLook = look;
  }
  return best;
}

std::vector<RestingFit> fitResting(const DetectionView& view, const Cluster& cluster,
                                   const std::vector<Eigen::Vector3f>& points,
                                   const SiftIndex& index, const RefineIndex& refine,
                                   const RestingFitParams& params, const ProgressSink* cancel) {
  std::vector<RestingFit> out;
  const double norm = cluster.plane.head<3>().norm();
  if (!params.enabled || !(norm > 0) || !cluster.plane.allFinite() || points.size() < 10)
    return out;
  const Eigen::Vector3d n = cluster.plane.head<3>() / norm;
  const double d = cluster.plane[3] / norm;
  auto horizontal = [&](const Eigen::Vector3d& v) -> Eigen::Vector3d { return v - v.dot(n) * n; };
  Eigen::Vector3d foot = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3f& p : points)
    foot += p.cast<double>();
  foot /= double(points.size());
  // The camera looks at the cluster along `toward` (on the plane): the points it sees are the
  // near side, so the object's centre lies beyond their centroid.
  Eigen::Vector3d toward = horizontal(foot);
  if (!(toward.norm() > 1e-6)) toward = horizontal(Eigen::Vector3d::UnitZ());
  toward.normalize();
  // Every start is first aligned coarsely on a few points; only each object's best start is
  // aligned on all of them and judged (aligning every start fully cost 8 times as much).
  const std::vector<Eigen::Vector3f> coarse = restingFitSample(points, params.coarsePoints);
  // alignOnPlane aligns every point it is given (RefineParams::maxPoints is PCL ICP's).
  const RefineParams capture{params.captureDistance, params.coarseIterations, 0};
  const RefineParams settle{params.radius, params.settleIterations, 0};
  const ModelSet& models = index.models();
  for (std::size_t o = 0; o < models.objects.size(); ++o) {
    if (cancel) cancel->throwIfCancelled();
    const std::array<double, 6>& lows = index.faceLows(int(o));
    const Box box = boxOf(lows);
    Eigen::Isometry3d start = Eigen::Isometry3d::Identity();
    long bestNear = -1;
    for (int k = 0; k < 6; ++k) {
      const double height = -(lows[std::size_t(k)] + lows[std::size_t(k ^ 1)]);
      if (!(std::fabs(height - double(cluster.height)) <= params.heightTolerance)) continue;
      if (cancel) cancel->throwIfCancelled();
      const Eigen::Matrix3d up =
          Eigen::Quaterniond::FromTwoVectors(faceAxis(k), n).toRotationMatrix();
      for (int j = 0; j < std::max(1, params.turns); ++j) {
        const Eigen::Matrix3d r =
            Eigen::AngleAxisd(2 * kPi * j / std::max(1, params.turns), n).toRotationMatrix() * up;
        // Half the model's depth along the line of sight; the near side's centroid is about
        // 0.7 of it in front of the centre (a box's front face: all of it, a can's: 0.64).
        double depth = 0;
        for (int a = 0; a < 3; ++a)
          depth += std::fabs(toward.dot(r.col(a))) * box.half[a];
        const Eigen::Vector3d centre = horizontal(foot) + 0.7 * depth * toward;
        Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
        pose.linear() = r;
        pose.translation() = centre - horizontal(r * box.centre) - (d + lows[std::size_t(k)]) * n;
        pose = refine.alignOnPlane(int(o), pose, coarse, n, capture);
        const std::vector<char> near = refine.nearModel(int(o), pose, coarse, params.radius);
        const long count = std::count(near.begin(), near.end(), 1);
        if (count > bestNear) bestNear = count, start = pose;
      }
    }
    if (bestNear < 0) continue;
    const RestingFit best =
        judgeFit(view, models, refine, int(o),
                 refine.alignOnPlane(int(o), start, points, n, settle), points, params);
    if (best.explained >= params.minExplained && best.seenThrough <= params.maxSeenThrough)
      out.push_back(best);
  }
  std::sort(out.begin(), out.end(),
            [](const RestingFit& a, const RestingFit& b) { return a.score() > b.score(); });
  return out;
}

}  // namespace gts::detect
