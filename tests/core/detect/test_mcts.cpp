// Global hypothesis verification: the tree search finds the exhaustive optimum where the space
// is small enough to enumerate, keeps one hypothesis per cluster, is deterministic for a seed
// and augments with confident hypotheses; the depth reward matches a case computed by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <memory>
#include <random>

#include "gts/detect/depth_reward.h"
#include "gts/detect/mcts.h"
#include "gts/synth/meshes.h"

namespace gts::detect {
namespace {

// A reward with interactions: each active hypothesis adds its own value, and some pairs of
// hypotheses of different clusters (objects that would intersect, or explain the same pixels)
// cost more together than apart.
struct RandomReward {
  std::map<std::pair<int, int>, double> own;
  std::map<std::pair<std::pair<int, int>, std::pair<int, int>>, double> pair;
  RandomReward(const std::vector<std::vector<double>>& conf, unsigned seed) {
    std::mt19937 rng(seed);
    std::normal_distribution<double> n(0.0, 100.0);
    for (std::size_t c = 0; c < conf.size(); ++c)
      for (std::size_t h = 0; h < conf[c].size(); ++h) {
        own[{int(c), int(h)}] = n(rng);
        for (std::size_t c2 = c + 1; c2 < conf.size(); ++c2)
          for (std::size_t h2 = 0; h2 < conf[c2].size(); ++h2)
            pair[{{int(c), int(h)}, {int(c2), int(h2)}}] = -std::fabs(n(rng)) * (rng() % 3 == 0);
      }
  }
  double operator()(const Solution& s) const {
    double r = 0;
    for (std::size_t c = 0; c < s.size(); ++c) {
      if (s[c] < 0) continue;
      r += own.at({int(c), s[c]});
      for (std::size_t c2 = c + 1; c2 < s.size(); ++c2)
        if (s[c2] >= 0) r += pair.at({{int(c), s[c]}, {int(c2), s[c2]}});
    }
    return r;
  }
};

double exhaustiveBest(const std::vector<std::vector<double>>& conf, const RandomReward& reward) {
  Solution s(conf.size(), -1);
  double best = -INFINITY;
  std::function<void(std::size_t)> walk = [&](std::size_t c) {
    if (c == conf.size()) {
      best = std::max(best, reward(s));
      return;
    }
    for (int h = -1; h < int(conf[c].size()); ++h) {
      s[c] = h;
      walk(c + 1);
    }
    s[c] = -1;
  };
  walk(0);
  return best;
}

std::vector<std::vector<double>> randomConfidences(std::mt19937& rng, int clusters, int most) {
  std::vector<std::vector<double>> conf(static_cast<std::size_t>(clusters));
  for (auto& c : conf) {
    c.resize(std::size_t(1 + rng() % unsigned(most)));
    for (double& x : c)
      x = std::uniform_real_distribution<double>(0.0, 1.0)(rng);
  }
  return conf;
}

TEST(Mcts, FindsTheExhaustiveOptimumOfSmallCasesWithOneHypothesisPerCluster) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 40; ++trial) {
    const auto conf = randomConfidences(rng, 1 + int(rng() % 3), 3);
    const RandomReward reward(conf, unsigned(trial));
    std::map<Solution, int> calls;
    MctsParams p;
    p.augmentConfidence = INFINITY;
    const MctsResult r = searchHypotheses(
        conf,
        [&](const Solution& s) {
          EXPECT_EQ(s.size(), conf.size());
          for (std::size_t c = 0; c < s.size(); ++c) {
            EXPECT_GE(s[c], -1);
            EXPECT_LT(s[c], int(conf[c].size()));
          }
          ++calls[s];
          return reward(s);
        },
        p);
    EXPECT_DOUBLE_EQ(r.reward, exhaustiveBest(conf, reward)) << "trial " << trial;
    EXPECT_DOUBLE_EQ(reward(r.searched), r.reward);
    EXPECT_EQ(r.solution, r.searched);
    EXPECT_EQ(r.evaluations, int(calls.size()));
    for (const auto& [s, n] : calls)
      EXPECT_EQ(n, 1) << "a solution was evaluated twice";
  }
}

TEST(Mcts, TheSameSeedGivesTheSameSearchAndTheBudgetHolds) {
  std::mt19937 rng(3);
  const auto conf = randomConfidences(rng, 6, 5);  // up to 6^6 solutions: far beyond 300
  const RandomReward reward(conf, 11);
  MctsParams p;
  p.iterations = 300;
  int calls = 0;
  auto counted = [&](const Solution& s) {
    ++calls;
    return reward(s);
  };
  const MctsResult a = searchHypotheses(conf, counted, p);
  const int first = calls;
  const MctsResult b = searchHypotheses(conf, counted, p);
  EXPECT_EQ(a.searched, b.searched);
  EXPECT_EQ(a.reward, b.reward);
  EXPECT_EQ(calls - first, first);
  EXPECT_EQ(a.iterations, 300);
  // One evaluation for the empty solution, at most two per iteration, and the coordinate
  // ascent's: per pass, every other choice of every cluster.
  int choices = 0;
  for (const auto& c : conf)
    choices += int(c.size());
  EXPECT_LE(first, 1 + 2 * p.iterations + p.refinePasses * choices);
  // Better than the most confident hypothesis of every cluster, or as good.
  Solution top(conf.size());
  for (std::size_t c = 0; c < conf.size(); ++c)
    top[c] = int(std::max_element(conf[c].begin(), conf[c].end()) - conf[c].begin());
  EXPECT_GE(a.reward, std::min(reward(top), reward(Solution(conf.size(), -1))));
}

TEST(Mcts, ConfidentHypothesesTheRewardRejectedAreAddedBack) {
  // Cluster 1's only hypothesis always lowers the reward, but is very confident.
  const std::vector<std::vector<double>> conf = {{0.5, 0.2}, {0.95}, {0.3}};
  auto reward = [](const Solution& s) {
    return (s[0] == 0 ? 10.0 : 0.0) + (s[1] == 0 ? -5.0 : 0.0) + (s[2] == 0 ? -1.0 : 0.0);
  };
  MctsParams p;
  const MctsResult r = searchHypotheses(conf, reward, p);
  EXPECT_EQ(r.searched, (Solution{0, -1, -1}));
  EXPECT_EQ(r.reward, 10.0);
  EXPECT_EQ(r.solution, (Solution{0, 0, -1})) << "cluster 1 is confident enough, 2 is not";
  p.augmentConfidence = INFINITY;
  EXPECT_EQ(searchHypotheses(conf, reward, p).solution, r.searched);
  // No clusters: nothing to search, the empty solution.
  const MctsResult none = searchHypotheses(
      {}, [](const Solution&) { return 0.0; }, p);
  EXPECT_TRUE(none.solution.empty());
}

// A 10 cm box 0.85-0.95 m in front of the camera, its top facing it, on a table facing the
// camera 1 m away.
struct BoxOnTable {
  CameraIntrinsics k;
  Renderer renderer;
  int box = -1;
  Eigen::Vector4d plane{0, 0, -1, 1.0};  // z = 1, normal towards the camera
  static constexpr double kHalf = 0.05, kTop = 0.85;
  BoxOnTable() {
    box = renderer.addMesh(std::make_shared<Mesh>(
        synth::makeBoxMesh(2 * kHalf, 2 * kHalf, 0.1, synth::boxAtlas(2 * kHalf, 2 * kHalf))));
  }
  // Model z up -> camera -z; the box's bottom centre at (x, 0, 0.95 + dz).
  Eigen::Isometry3d pose(double x, double dz = 0) const {
    return Eigen::Translation3d(x, 0, 0.95 + dz) *
           Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX());
  }
  // The depth of the scene with the box at `x`, pixel by pixel from the geometry.
  cv::Mat expected(double x, double dz = 0) const {
    cv::Mat d(k.height, k.width, CV_32F);
    for (int v = 0; v < k.height; ++v)
      for (int u = 0; u < k.width; ++u) {
        const double rx = (u - k.cx) / k.fx, ry = (v - k.cy) / k.fy, top = kTop + dz;
        const bool onBox = std::fabs(rx * top - x) < kHalf && std::fabs(ry * top) < kHalf;
        d.at<float>(v, u) = float(onBox ? top : 1.0);
      }
    return d;
  }
};

TEST(DepthReward, MatchesACaseComputedByHand) {
  const BoxOnTable s;
  const cv::Mat observed = s.expected(0);
  const cv::Rect all(0, 0, s.k.width, s.k.height);
  const DepthReward delta1(s.renderer, s.k, observed, s.plane, all, {RewardKind::Delta1, 0.01});
  const double pixels = double(all.area());
  int boxPixels = 0;
  for (int v = 0; v < observed.rows; ++v)
    for (int u = 0; u < observed.cols; ++u)
      boxPixels += observed.at<float>(v, u) < 0.9f;
  ASSERT_GT(boxPixels, 3000);
  // The right box: every pixel agrees.
  EXPECT_EQ(delta1({{s.box, s.pose(0)}}), pixels);
  // No box: the table behind it disagrees on the box's pixels.
  EXPECT_EQ(delta1({}), pixels - 2 * boxPixels);
  // Moved 4 cm sideways: the pixels of either square but not both disagree.
  const cv::Mat moved = s.expected(0.04);
  int differ = 0;
  for (int v = 0; v < observed.rows; ++v)
    for (int u = 0; u < observed.cols; ++u)
      differ += std::fabs(moved.at<float>(v, u) - observed.at<float>(v, u)) > 0.01f;
  EXPECT_EQ(delta1({{s.box, s.pose(0.04)}}), pixels - 2 * differ);

  // Composed from hypotheses rendered once each: the same rewards, alone and together (the
  // nearer box hides the other where they overlap).
  DepthReward composed(s.renderer, s.k, observed, s.plane, all, {RewardKind::Delta1, 0.01});
  const int right = composed.add({s.box, s.pose(0)});
  const int moved4 = composed.add({s.box, s.pose(0.04)});
  const int nearer = composed.add({s.box, s.pose(0.02, -0.05)});
  EXPECT_EQ(composed.reward({}), delta1({}));
  EXPECT_EQ(composed.reward({right}), pixels);
  EXPECT_EQ(composed.reward({moved4}), pixels - 2 * differ);
  EXPECT_EQ(composed.reward({right, nearer}),
            delta1({{s.box, s.pose(0)}, {s.box, s.pose(0.02, -0.05)}}));
  EXPECT_EQ(composed.reward({moved4, right, nearer}),
            delta1({{s.box, s.pose(0)}, {s.box, s.pose(0.04)}, {s.box, s.pose(0.02, -0.05)}}));

  // delta2, tau 3 cm, the box 1 cm too far: each of its pixels earns 1 - 1/3.
  const DepthReward delta2(s.renderer, s.k, observed, s.plane, all, {RewardKind::Delta2, 0.03});
  EXPECT_NEAR(delta2({{s.box, s.pose(0, 0.01)}}), (pixels - boxPixels) + boxPixels * (2.0 / 3.0),
              boxPixels * 1e-4);
  // A region: only its pixels count; pixels without an observation and off the table count
  // against delta1 and nothing for delta2.
  cv::Mat holes = observed.clone();
  holes(cv::Rect(0, 0, 10, 10)).setTo(std::nanf(""));
  const DepthReward corner(s.renderer, s.k, holes, std::nullopt, cv::Rect(-5, -5, 20, 20),
                           {RewardKind::Delta1, 0.01});
  EXPECT_EQ(corner.region(), cv::Rect(0, 0, 15, 15));
  EXPECT_EQ(corner({}), -(15.0 * 15 - 100));  // neither has depth on the 100 holes
}

}  // namespace
}  // namespace gts::detect
