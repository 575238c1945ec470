#include "gts/detect/mcts.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <random>

namespace gts::detect {

namespace {

struct Move {
  int cluster = 0, hypothesis = 0;
};

struct Node {
  Solution solution;
  int parent = -1;
  std::vector<int> children;
  std::vector<Move> untried;  // hypotheses of inactive clusters not yet expanded from here
  double value = -std::numeric_limits<double>::infinity();  // best reward back-propagated
  int visits = 0;
};

class Search {
 public:
  Search(const std::vector<std::vector<double>>& confidences,
         const std::function<double(const Solution&)>& reward, const MctsParams& params)
      : conf_(confidences), reward_(reward), params_(params), rng_(params.seed) {}

  MctsResult run() {
    MctsResult out;
    nodes_.push_back(makeNode(Solution(conf_.size(), -1), -1));
    best_ = nodes_[0].solution;
    bestReward_ = evaluate(best_);
    for (int it = 0; it < params_.iterations; ++it) {
      int n = select();
      if (n < 0) break;  // every node expanded: the whole space has been seen
      out.iterations = it + 1;
      int leaf = n;
      if (!nodes_[std::size_t(n)].untried.empty()) leaf = expand(n);
      double r = evaluate(nodes_[std::size_t(leaf)].solution);
      // The rollout: the new solution completed by the default policy. What is carried back is
      // the better of the two rewards, and a node keeps the best carried through it: the search
      // looks for the best solution below a node, not the average one (a terminal rollout keeps
      // every cluster's hypothesis, so its reward alone would hide that leaving a false one out
      // is better).
      r = std::max(r, evaluate(rollout(nodes_[std::size_t(leaf)].solution)));
      for (int k = leaf; k >= 0; k = nodes_[std::size_t(k)].parent) {
        nodes_[std::size_t(k)].value = std::max(nodes_[std::size_t(k)].value, r);
        ++nodes_[std::size_t(k)].visits;
      }
    }
    // Coordinate ascent from the best solution: each cluster in turn tries its other hypotheses
    // and none, keeping what raises the reward, until a pass changes nothing. 300 iterations
    // seldom reach the depth of a view with 8 objects along the best path (the root alone has
    // 40 children to expand), and on the generator's scenes the search then returned solutions
    // a single change away from better ones.
    for (int pass = 0; pass < params_.refinePasses; ++pass) {
      bool changed = false;
      for (std::size_t c = 0; c < conf_.size(); ++c)
        for (int h = -1; h < int(conf_[c].size()); ++h) {
          if (h == best_[c]) continue;
          Solution s = best_;
          s[c] = h;
          const double before = bestReward_;
          evaluate(s);  // takes it as best_ when better
          changed |= bestReward_ > before;
        }
      if (!changed) break;
    }
    out.searched = best_;
    out.reward = bestReward_;
    out.evaluations = int(memo_.size());
    out.solution = best_;
    for (std::size_t c = 0; c < conf_.size(); ++c) {
      if (out.solution[c] >= 0 || conf_[c].empty()) continue;
      const auto top = std::max_element(conf_[c].begin(), conf_[c].end());
      if (*top >= params_.augmentConfidence) out.solution[c] = int(top - conf_[c].begin());
    }
    return out;
  }

 private:
  Node makeNode(Solution s, int parent) const {
    Node n;
    for (std::size_t c = 0; c < conf_.size(); ++c)
      if (s[c] < 0)
        for (std::size_t h = 0; h < conf_[c].size(); ++h)
          n.untried.push_back({int(c), int(h)});
    n.solution = std::move(s);
    n.parent = parent;
    return n;
  }

  double evaluate(const Solution& s) {
    const auto found = memo_.find(s);
    if (found != memo_.end()) return found->second;
    const double r = reward_(s);
    memo_.emplace(s, r);
    lo_ = std::min(lo_, r);
    hi_ = std::max(hi_, r);
    if (r > bestReward_) bestReward_ = r, best_ = s;
    return r;
  }

  // UCB1 down the tree to a node with hypotheses left to expand; -1 when there is none.
  int select() {
    int n = 0;
    while (nodes_[std::size_t(n)].untried.empty()) {
      const Node& node = nodes_[std::size_t(n)];
      int next = -1;
      double bestScore = -std::numeric_limits<double>::infinity();
      // UCB1 on the best reward below each child. Rewards are pixel counts: scaled to [0, 1] by
      // the range seen so far, so that the exploration term has the weight UCB1 gives it.
      const double span = hi_ > lo_ ? hi_ - lo_ : 1.0;
      for (int c : node.children) {
        const Node& child = nodes_[std::size_t(c)];
        if (exhausted(c)) continue;
        const double mean = (child.value - lo_) / span;
        const double score =
            mean + params_.exploration * std::sqrt(std::log(double(node.visits)) / child.visits);
        if (score > bestScore) bestScore = score, next = c;
      }
      if (next < 0) return -1;
      n = next;
    }
    return n;
  }

  // Nothing left to expand at or below node n.
  bool exhausted(int n) {
    const auto known = exhausted_.find(n);
    if (known != exhausted_.end()) return true;
    const Node& node = nodes_[std::size_t(n)];
    if (!node.untried.empty()) return false;
    for (int c : node.children)
      if (!exhausted(c)) return false;
    exhausted_.emplace(n, true);
    return true;
  }

  // Drawn in proportion to `weights` (uniformly when they are all zero).
  std::size_t draw(const std::vector<double>& weights) {
    double total = 0;
    for (double w : weights)
      total += std::max(0.0, w);
    if (!(total > 0))
      return std::uniform_int_distribution<std::size_t>(0, weights.size() - 1)(rng_);
    double u = std::uniform_real_distribution<double>(0.0, total)(rng_);
    for (std::size_t i = 0; i < weights.size(); ++i)
      if ((u -= std::max(0.0, weights[i])) < 0) return i;
    return weights.size() - 1;
  }

  // The paper's tree policy: an inactive cluster in proportion to the summed confidence of its
  // hypotheses among `moves`, then one of those in proportion to its confidence.
  std::size_t pick(const std::vector<Move>& moves) {
    std::vector<int> clusters;
    std::vector<double> sums;
    for (const Move& m : moves) {
      auto at = std::find(clusters.begin(), clusters.end(), m.cluster);
      if (at == clusters.end()) {
        clusters.push_back(m.cluster);
        sums.push_back(0);
        at = clusters.end() - 1;
      }
      sums[std::size_t(at - clusters.begin())] +=
          conf_[std::size_t(m.cluster)][std::size_t(m.hypothesis)];
    }
    const int cluster = clusters[draw(sums)];
    std::vector<std::size_t> of;
    std::vector<double> weights;
    for (std::size_t i = 0; i < moves.size(); ++i)
      if (moves[i].cluster == cluster) {
        of.push_back(i);
        weights.push_back(conf_[std::size_t(cluster)][std::size_t(moves[i].hypothesis)]);
      }
    return of[draw(weights)];
  }

  int expand(int n) {
    std::vector<Move>& untried = nodes_[std::size_t(n)].untried;
    const std::size_t i = pick(untried);
    const Move m = untried[i];
    untried.erase(untried.begin() + std::ptrdiff_t(i));
    Solution s = nodes_[std::size_t(n)].solution;
    s[std::size_t(m.cluster)] = m.hypothesis;
    nodes_.push_back(makeNode(std::move(s), n));
    const int child = int(nodes_.size()) - 1;
    nodes_[std::size_t(n)].children.push_back(child);
    return child;
  }

  Solution rollout(Solution s) {
    for (;;) {
      std::vector<Move> moves;
      for (std::size_t c = 0; c < conf_.size(); ++c)
        if (s[c] < 0)
          for (std::size_t h = 0; h < conf_[c].size(); ++h)
            moves.push_back({int(c), int(h)});
      if (moves.empty()) return s;
      const Move m = moves[pick(moves)];
      s[std::size_t(m.cluster)] = m.hypothesis;
    }
  }

  const std::vector<std::vector<double>>& conf_;
  const std::function<double(const Solution&)>& reward_;
  const MctsParams& params_;
  std::mt19937 rng_;
  std::vector<Node> nodes_;
  std::map<Solution, double> memo_;
  std::map<int, bool> exhausted_;
  Solution best_;
  double bestReward_ = -std::numeric_limits<double>::infinity();
  double lo_ = std::numeric_limits<double>::infinity();
  double hi_ = -std::numeric_limits<double>::infinity();
};

}  // namespace

MctsResult searchHypotheses(const std::vector<std::vector<double>>& confidences,
                            const std::function<double(const Solution&)>& reward,
                            const MctsParams& params) {
  return Search(confidences, reward, params).run();
}

}  // namespace gts::detect
