#pragma once
// Global hypothesis verification by Monte Carlo tree search, as in "pose verification by MCTS
// with constrained physics" (section III-B): which subset of a view's hypotheses, at most one per
// cluster (object instance), best explains the view. A solution is, per cluster, the index of its
// active hypothesis or none. The search starts from the empty solution and activates one
// hypothesis per expansion; a cluster's hypothesis never changes once active (other subtrees hold
// the alternatives). Selection by UCB1, expansion guided by the hypotheses' confidences (a
// cluster drawn in proportion to the summed confidence of its hypotheses, then one of them in
// proportion to its own), a rollout by the same policy to a solution with every cluster active,
// back-propagation of the best reward below a node, a fixed iteration budget; the best solution
// evaluated, improved by coordinate ascent, is returned, augmented with the high-confidence
// hypotheses of the clusters it left empty.
//
// The reward is the caller's (depth_reward.h renders it); the search evaluates each distinct
// solution once.
#include <functional>
#include <vector>

namespace gts::detect {

struct MctsParams {
  int iterations = 300;                     // expansions; each evaluates at most two new solutions
  double exploration = 1.4142135623730951;  // UCB1's c (sqrt 2)
  unsigned seed = 1;                        // the same input and seed give the same result
  // After the search, a cluster left empty gets its best hypothesis when that one's confidence
  // is at least this (the paper's augmentation: the reward can be too strict). Infinity = off.
  double augmentConfidence = 0.9;
  // Passes of coordinate ascent over the clusters after the search (not in the paper: see
  // mcts.cpp); 0 = the paper's search alone.
  int refinePasses = 3;
};

// Per cluster, the index of its active hypothesis; -1 = none.
using Solution = std::vector<int>;

struct MctsResult {
  Solution solution;    // the best evaluated, then augmented
  Solution searched;    // the best evaluated, before augmentation
  double reward = 0;    // of `searched`
  int iterations = 0;   // run (fewer when the whole tree was expanded sooner)
  int evaluations = 0;  // distinct solutions whose reward was computed
};

// `confidences[c][h]` is hypothesis h of cluster c's confidence, >= 0 (all zero in a cluster:
// drawn uniformly). `reward` is called once per distinct solution, from this thread.
MctsResult searchHypotheses(const std::vector<std::vector<double>>& confidences,
                            const std::function<double(const Solution&)>& reward,
                            const MctsParams& params = {});

}  // namespace gts::detect
