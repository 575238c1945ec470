#pragma once
// The reward of a candidate solution with constrained physics (physics.h): the solution's
// hypotheses are settled together, then rendered and compared (depth_reward.h).
//
// Made cheap without changing the result: objects that cannot touch do not interact, so a
// solution's hypotheses are grouped by the overlap of the space each can sweep while settling
// (its bounds before and after settling alone, widened by a margin), each group is simulated on
// its own, and a group already simulated for another solution is reused with its renders. Most
// groups are single hypotheses, settled and rendered once per view.
#include <map>
#include <optional>
#include <vector>

#include "gts/detect/depth_reward.h"
#include "gts/detect/physics.h"

namespace gts::detect {

struct SettledHypothesis {
  int mesh = 0;                                            // Renderer handle (DepthReward)
  const ConvexParts* parts = nullptr;                      // not owned, not empty
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  // as detected, model -> camera
  std::vector<Anchor> anchors;
};

class SettledReward {
 public:
  // `reward` and the hypotheses' parts must outlive this.
  SettledReward(DepthReward& reward, std::optional<Eigen::Vector4d> plane, PhysicsParams params);

  int add(SettledHypothesis h);  // settles it alone; returns its id
  // The reward of hypotheses `ids` settled together.
  double reward(const std::vector<int>& ids);
  // Their poses settled together, in the order of `ids`.
  std::vector<Eigen::Isometry3d> settled(const std::vector<int>& ids);
  int simulations() const { return simulations_; }  // settle() calls so far

 private:
  struct Group {
    std::vector<Eigen::Isometry3d> poses;  // of the group's ids, in order
    std::vector<int> patches;              // DepthReward handles of the settled hypotheses
  };
  const Group& group(const std::vector<int>& ids);  // ids sorted
  std::vector<std::vector<int>> groups(std::vector<int> ids) const;

  DepthReward& reward_;
  std::optional<Eigen::Vector4d> plane_;
  PhysicsParams params_;
  std::vector<SettledHypothesis> hypotheses_;
  std::vector<Eigen::AlignedBox3d> reach_;  // per hypothesis, the space it can sweep
  std::map<std::vector<int>, Group> cache_;
  int simulations_ = 0;
};

// A candidate's anchors: its correspondences (object point, camera point) that its pose explains
// within `tolerance`, confidence falling linearly from 1 at no residual to 0 at `tolerance`.
std::vector<Anchor> anchorsFrom(
    const std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>>& pairs,
    const Eigen::Isometry3d& pose, double tolerance);

}  // namespace gts::detect
