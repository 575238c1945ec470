#pragma once
// The hand-set rules that declare a detection without blending (section V-A/B of the paper):
// for one cluster, the candidate with the best RANSAC score is declared only when
// - the ratio test passes: its RANSAC score is at least rNN times the runner-up's;
// - the colour check passes: its colour verification score is more than rColor of the cluster's
//   colour features;
// - it ranks first in at least half of the model scores (RANSAC, SIFT, colour, shape).
// The decision says which rule declared or rejected it, for the GUI and the breakdown.
#include <array>
#include <string>
#include <vector>

namespace gts::detect {

// One candidate object's scores for one cluster.
struct CandidateScores {
  int object = -1;                    // index into the model set
  int ransac = 0;                     // s_NN
  std::array<int, 3> verification{};  // s_sift, s_color, s_shape
};

struct RuleParams {
  double rNN = 1.5;     // the paper's ratio
  double rColor = 0.3;  // share of the cluster's colour features the pose must confirm
  int minRansac = 5;    // fewer consistent features are no pose at all
};

enum class Rule { Declared, NoCandidate, TooFewInliers, RatioTest, ColorCheck, HalfOfScores };
const char* toString(Rule r);

struct RuleDecision {
  int object = -1;  // the best candidate (by RANSAC score), -1 when none
  bool declared = false;
  Rule rule = Rule::NoCandidate;  // Declared, or the first rule that rejected it
  double ratio = 0;               // best / runner-up RANSAC score (inf without a runner-up)
  double colorRatio = 0;          // s_color / colour features of the cluster
  int firstIn = 0;                // model scores in which the best ranks first (of 4)
  std::string reason;             // in words
};

RuleDecision applyRules(const std::vector<CandidateScores>& candidates, int colorFeatures,
                        const RuleParams& params = {});

}  // namespace gts::detect
