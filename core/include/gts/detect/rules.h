#pragma once
// The hand-set rules that declare a detection without blending (section V-A/B of the paper),
// for one cluster:
// - the colour ratio check: a candidate is plausible when its colour verification score is more
//   than rColor of the cluster's colour features that its pose puts on the object (no fewer
//   than half of them: colorShare), so that two touching objects clustered as one can each
//   pass;
// - the best candidate is the plausible one with the highest RANSAC score (when none is
//   plausible, the highest RANSAC score, rejected by the colour check);
// - the ratio test: its RANSAC score is at least rNN times the best other plausible one's. A
//   look-alike (the same shape and print in another colour) fits the same SIFT features with the
//   same pose and would fail every ratio test, though colour tells it apart at once: the paper
//   brings colour in for exactly these (its Odwalla flavours), so a rival colour rules out is no
//   rival;
// - it ranks first in at least half of the model scores (RANSAC, SIFT, colour, shape).
// When the ratio test or the half-of-scores rule turns the best down, a plausible candidate
// whose RANSAC score is within r_NN of the best's (RANSAC cannot tell them apart) and that
// ranks first in at least leadOverRatio of the four scores is declared instead: with few
// texture cues RANSAC scores are low and alike, "rendering the ratio test unreliable", and the
// verification scores are what the paper adds for exactly that case (section V-B).
// The decision says which rule declared or rejected it, for the GUI and the breakdown.
//
// With blending (blend.h) the ratio test and the half-of-scores rule give way to the blended
// score: the plausible candidate with the highest blended score is the best, declared when that
// score reaches blendThreshold (the paper's second threshold, which rejects imposters). The
// colour check stays, as the paper keeps both thresholds.
#include <array>
#include <limits>
#include <string>
#include <vector>

namespace gts::detect {

// One candidate object's scores for one cluster.
struct CandidateScores {
  int object = -1;                    // its index among the cluster's candidates
  int ransac = 0;                     // s_NN
  std::array<int, 3> verification{};  // s_sift, s_color, s_shape
  // Colour features the pose puts on the object's surface (see colorShare); -1: all of them.
  int colorOnSurface = -1;
  // w . phi of the blender in use (blend.h); NaN without blending.
  double blended = std::numeric_limits<double>::quiet_NaN();
  // Its pose is a resting fit (resting_fit.h): the cluster's shape, not RANSAC's consensus,
  // placed it, so minRansac does not apply to it.
  bool restingFit = false;
};

struct RuleParams {
  double rNN = 1.5;  // the paper's ratio
  // Share of the cluster's colour features the pose must confirm. NaN: learnt from the models'
  // held-out training views (learnColorRatio), which the Detector does on construction.
  double rColor = std::numeric_limits<double>::quiet_NaN();
  // Fewer consistent features are no pose at all. A resting fit needs none: it is accepted only
  // when it explains most of the cluster and the sensor does not see through it, and a plain
  // object gives RANSAC nothing to count (on the default dataset all 41 right-pose candidates
  // this rule turned down were fits, 27 of them plain cans).
  int minRansac = 5;
  // First places in the four model scores that declare a plausible candidate the ratio test or
  // the half-of-scores rule turned down (5: never). On the default dataset 3 found 27 more
  // objects for 11 more false positives (Willow-Vis F 0.709 -> 0.716, imposters 43 -> 44).
  int leadOverRatio = 3;
  // A candidate is first in a score when no other scores more than this share above it. The
  // SIFT and shape verification scores count the cluster's features a pose confirms, nearly all
  // of them for any pose that covers the cluster: one or two features apart is noise.
  double scoreTie = 0.05;
  // With blending: the blended score a cluster's best candidate needs to be declared.
  double blendThreshold = 0.0;
};

enum class Rule {
  Declared,
  NoCandidate,
  TooFewInliers,
  RatioTest,
  ColorCheck,
  HalfOfScores,
  BlendThreshold,
  // Decided by the global verification of the whole view (global_verify.h), over the rules.
  VerificationKept,
  VerificationLeftOut
};
const char* toString(Rule r);

struct RuleDecision {
  int object = -1;  // the best candidate (by RANSAC score, or by leadOverRatio), -1 when none
  bool declared = false;
  Rule rule = Rule::NoCandidate;  // Declared, or the first rule that rejected it
  double ratio = 0;               // best / runner-up RANSAC score (inf without a runner-up)
  double blended = std::numeric_limits<double>::quiet_NaN();  // the best's, with blending
  double colorRatio = 0;  // s_color / colour features of the cluster
  int firstIn = 0;        // model scores in which the best ranks first (of 4)
  // Declared by leadOverRatio: the candidate RANSAC ranked best, which the ratio test or the
  // half-of-scores rule turned down (its pose is refined too: other thresholds may pick it).
  int passedOver = -1;
  std::string reason;  // in words
};

RuleDecision applyRules(const std::vector<CandidateScores>& candidates, int colorFeatures,
                        const RuleParams& params = {});
// The decision with blending: every candidate's `blended` must be set.
RuleDecision applyBlendedRules(const std::vector<CandidateScores>& candidates, int colorFeatures,
                               const RuleParams& params = {});

}  // namespace gts::detect
