#include "gts/detect/settled_reward.h"

#include <algorithm>
#include <numeric>

namespace gts::detect {

namespace {

// How far beyond its bounds before and after settling alone a hypothesis is taken to reach: a
// group settled together moves its members a little differently than alone.
constexpr double kReachMargin = 0.005;  // metres

Eigen::AlignedBox3d bounds(const ConvexParts& parts, const Eigen::Isometry3d& pose) {
  Eigen::AlignedBox3d box;
  for (const auto& hull : parts.hulls)
    for (const Eigen::Vector3f& v : hull)
      box.extend(pose * v.cast<double>());
  return box;
}

// Poses that render the same to within a tenth of a millimetre (and about as little turn).
bool samePose(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return (a.translation() - b.translation()).norm() < 1e-4 &&
         Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle() < 1e-3;
}

}  // namespace

std::vector<Anchor> anchorsFrom(
    const std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>>& pairs,
    const Eigen::Isometry3d& pose, double tolerance) {
  std::vector<Anchor> out;
  for (const auto& [model, scene] : pairs) {
    const double residual = (pose * model - scene).norm();
    if (residual < tolerance) out.push_back({model, scene, 1 - residual / tolerance});
  }
  return out;
}

SettledReward::SettledReward(DepthReward& reward, std::optional<Eigen::Vector4d> plane,
                             PhysicsParams params)
    : reward_(reward), plane_(std::move(plane)), params_(params) {}

int SettledReward::add(SettledHypothesis h) {
  const int id = int(hypotheses_.size());
  hypotheses_.push_back(std::move(h));
  const SettledHypothesis& s = hypotheses_.back();
  reach_.emplace_back();  // filled below, once its own settling is known
  const Group& alone = group({id});
  Eigen::AlignedBox3d box = bounds(*s.parts, s.pose).extend(bounds(*s.parts, alone.poses[0]));
  box.min().array() -= kReachMargin;
  box.max().array() += kReachMargin;
  reach_[std::size_t(id)] = box;
  return id;
}

std::vector<std::vector<int>> SettledReward::groups(std::vector<int> ids) const {
  std::sort(ids.begin(), ids.end());
  // Connected components of overlapping reaches (a handful of hypotheses: quadratic is fine).
  std::vector<int> root(ids.size());
  std::iota(root.begin(), root.end(), 0);
  const auto find = [&](int i) {
    while (root[std::size_t(i)] != i)
      i = root[std::size_t(i)];
    return i;
  };
  for (std::size_t a = 0; a < ids.size(); ++a)
    for (std::size_t b = a + 1; b < ids.size(); ++b)
      if (reach_[std::size_t(ids[a])].intersects(reach_[std::size_t(ids[b])]))
        root[std::size_t(find(int(b)))] = find(int(a));
  std::map<int, std::vector<int>> byRoot;
  for (std::size_t i = 0; i < ids.size(); ++i)
    byRoot[find(int(i))].push_back(ids[i]);
  std::vector<std::vector<int>> out;
  for (auto& [r, g] : byRoot)
    out.push_back(std::move(g));
  return out;
}

const SettledReward::Group& SettledReward::group(const std::vector<int>& ids) {
  auto it = cache_.find(ids);
  if (it != cache_.end()) return it->second;
  std::vector<PhysicsBody> bodies;
  for (int id : ids) {
    const SettledHypothesis& h = hypotheses_[std::size_t(id)];
    bodies.push_back({h.parts, h.pose, h.anchors});
  }
  Group g;
  g.poses = settle(bodies, plane_, params_);
  ++simulations_;
  for (std::size_t i = 0; i < ids.size(); ++i) {
    // A member the others did not touch settles as it does alone: its render is reused.
    const auto alone = ids.size() > 1 ? cache_.find({ids[i]}) : cache_.end();
    if (alone != cache_.end() && samePose(alone->second.poses[0], g.poses[i]))
      g.patches.push_back(alone->second.patches[0]);
    else
      g.patches.push_back(reward_.add({hypotheses_[std::size_t(ids[i])].mesh, g.poses[i]}));
  }
  return cache_.emplace(ids, std::move(g)).first->second;
}

double SettledReward::reward(const std::vector<int>& ids) {
  std::vector<int> patches;
  for (const std::vector<int>& g : groups(ids)) {
    const Group& settled = group(g);
    patches.insert(patches.end(), settled.patches.begin(), settled.patches.end());
  }
  return reward_.reward(patches);
}

std::vector<Eigen::Isometry3d> SettledReward::settled(const std::vector<int>& ids) {
  std::vector<Eigen::Isometry3d> out(ids.size());
  for (const std::vector<int>& g : groups(ids)) {
    const Group& settled = group(g);
    for (std::size_t k = 0; k < g.size(); ++k)
      for (std::size_t i = 0; i < ids.size(); ++i)
        if (ids[i] == g[k]) out[i] = settled.poses[k];
  }
  return out;
}

}  // namespace gts::detect
