// The detector's parameters file (detect --params): overrides applied, defaults kept, and every
// mistake refused by name: a misspelt key must never silently keep its default.
#include <gtest/gtest.h>

#include <cmath>

#include "gts/common/error.h"
#include "gts/detect/params.h"

namespace gts::detect {
namespace {

void expectRefused(const std::string& text, const std::string& words) {
  try {
    parseDetectorParams(text, "P.json");
    FAIL() << "accepted: " << text;
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("P.json"), std::string::npos) << what;
    EXPECT_NE(what.find(words), std::string::npos) << what;
  }
}

TEST(DetectorParams, OverridesAreAppliedAndTheRestKeepThePapersValues) {
  const DetectorParams p = parseDetectorParams(
      R"({"rules": {"r_nn": 2.0, "r_color": 0.5}, "pose": {"iterations": 300},
          "features": {"stride": 10}, "verify_top": 3})",
      "P.json");
  EXPECT_DOUBLE_EQ(p.rules.rNN, 2.0);
  EXPECT_DOUBLE_EQ(p.rules.rColor, 0.5);
  EXPECT_EQ(p.pose.iterations, 300);
  EXPECT_EQ(p.features.stride, 10);
  EXPECT_EQ(p.verifyTop, 3);
  const DetectorParams defaults;
  EXPECT_DOUBLE_EQ(p.pose.eps3d, defaults.pose.eps3d);
  EXPECT_DOUBLE_EQ(p.segment.planeThreshold, defaults.segment.planeThreshold);
  EXPECT_EQ(defaults.features.stride, 20);  // the paper's test-time stride
  EXPECT_DOUBLE_EQ(defaults.rules.rNN, 1.5);
  EXPECT_TRUE(std::isnan(defaults.rules.rColor));  // learnt from the models
  // An empty object changes nothing.
  EXPECT_EQ(parseDetectorParams("{}", "P.json").pose.iterations, defaults.pose.iterations);
}

TEST(DetectorParams, MistakesAreRefusedByName) {
  expectRefused(R"({"pose": {"neighbors": 3}})", "pose.neighbors");
  expectRefused(R"({"pose": {"neighbors": 3}})", "neighbours");  // lists what it knows
  expectRefused(R"({"ransac": {}})", "unknown parameter group \"ransac\"");
  expectRefused(R"({"pose": {"iterations": "many"}})", "must be a number");
  expectRefused(R"({"pose": {"iterations": 2.5}})", "whole number");
  expectRefused(R"({"pose": {"eps3d": -1}})", "at least");
  expectRefused(R"({"features": {"sift_orientations": 8000}})",
                "features.sift_orientations must be at most 36");
  expectRefused(R"({"rules": 1.5})", "must be an object");
  expectRefused(R"([1, 2])", "JSON object");
  expectRefused(R"({"rules": {"r_nn": 1.5})", "not valid JSON");
  expectRefused(R"({"verification": {"method": "exhaustive"}})", "known: none, mcts");
  expectRefused(R"({"verification": {"reward": "delta3"}})", "delta1");
  expectRefused(R"({"verification": {"iterations": -1}})", "verification.iterations");
  expectRefused(R"({"verification": {"budget": 3}})", "top_k");
  expectRefused(R"({"split": {"max_objects": 0}})", "split.max_objects");
  expectRefused(R"({"verification": {"physics": 1}})", "true or false");
  expectRefused(R"({"verification": {"clusters": "some"}})", "\"declared\"");
  expectRefused(R"({"physics": {"steps": -1}})", "physics.steps");
  expectRefused(R"({"physics": {"mass": 1}})", "anchor_force");
}

TEST(DetectorParams, TheVerificationAndTheSplitAreParameters) {
  const DetectorParams p = parseDetectorParams(
      R"({"verification": {"method": "mcts", "reward": "delta2", "tau": 0.03, "top_k": 3,
          "iterations": 100, "refine_passes": 0, "physics": true, "clusters": "declared"}, "split": {"max_objects": 1},
          "physics": {"steps": 30, "anchor_force": 0.5}})",
      "P.json");
  EXPECT_TRUE(p.verify.physics);
  EXPECT_TRUE(p.verify.declaredOnly);
  EXPECT_EQ(p.verify.simulation.steps, 30);
  EXPECT_DOUBLE_EQ(p.verify.simulation.anchorForce, 0.5);
  EXPECT_EQ(p.verify.method, VerifyMethod::Mcts);
  EXPECT_EQ(p.verify.reward.kind, RewardKind::Delta2);
  EXPECT_DOUBLE_EQ(p.verify.reward.tau, 0.03);
  EXPECT_EQ(p.verify.topK, 3);
  EXPECT_EQ(p.verify.mcts.iterations, 100);
  EXPECT_EQ(p.verify.mcts.refinePasses, 0);
  EXPECT_EQ(p.split.maxObjects, 1);
  const DetectorParams q = parseDetectorParams(detectorParamsJson(p), "P.json");
  EXPECT_EQ(detectorParamsJson(q), detectorParamsJson(p));
  EXPECT_EQ(q.verify.reward.kind, RewardKind::Delta2);
  EXPECT_TRUE(q.verify.physics);
  EXPECT_TRUE(q.verify.declaredOnly);
  EXPECT_EQ(q.verify.simulation.steps, 30);
  // The defaults: no verification, delta1 at 1 cm (the paper on LINEMOD), 300 iterations.
  const DetectorParams d;
  EXPECT_EQ(d.verify.method, VerifyMethod::None);
  EXPECT_EQ(d.verify.reward.kind, RewardKind::Delta1);
  EXPECT_EQ(d.verify.mcts.iterations, 300);
  EXPECT_FALSE(d.verify.physics);
}

TEST(DetectorParams, EveryParameterRoundTrips) {
  DetectorParams p;
  p.rules.rColor = 0.42;
  p.segment.maxDistance = 2.5;
  p.pose.seed = 7;
  const DetectorParams q = parseDetectorParams(detectorParamsJson(p), "P.json");
  EXPECT_DOUBLE_EQ(q.rules.rColor, 0.42);
  EXPECT_DOUBLE_EQ(q.segment.maxDistance, 2.5);
  EXPECT_EQ(q.pose.seed, 7u);
  EXPECT_EQ(detectorParamsJson(q), detectorParamsJson(p));
  // r_color still to be learnt stays so.
  EXPECT_TRUE(std::isnan(parseDetectorParams(detectorParamsJson({}), "P.json").rules.rColor));
}

// A stored run is decided again with the rules it was detected with: one written before
// lead_over_ratio existed has the rule off, one written since keeps its value.
TEST(DetectorParams, AStoredRunWithoutARuleOfLaterVersionsHasItOff) {
  const std::string now = detectorParamsJson(DetectorParams{});
  EXPECT_EQ(storedRunParams(now, "run").rules.leadOverRatio, DetectorParams{}.rules.leadOverRatio);
  EXPECT_EQ(storedRunParams(R"({"rules": {"r_nn": 1.5, "min_ransac": 5}})", "old run")
                .rules.leadOverRatio,
            5);
  EXPECT_EQ(storedRunParams(R"({"rules": {"lead_over_ratio": 4}})", "run").rules.leadOverRatio, 4);
  // A user's parameters keep the default.
  EXPECT_EQ(parseDetectorParams(R"({"rules": {"r_nn": 1.5}})", "P.json").rules.leadOverRatio, 3);
  // Likewise the resting fits: a run from before them was detected without.
  EXPECT_EQ(storedRunParams(now, "run").restingFit.enabled, DetectorParams{}.restingFit.enabled);
  EXPECT_EQ(storedRunParams(R"({"rules": {"r_nn": 1.5}})", "old run").restingFit.enabled, 0);
  EXPECT_EQ(storedRunParams(R"({"resting_fit": {"enabled": 1}})", "run").restingFit.enabled, 1);
  const DetectorParams fit =
      parseDetectorParams(R"({"resting_fit": {"turns": 12, "min_explained": 0.5}})", "P.json");
  EXPECT_EQ(fit.restingFit.turns, 12);
  EXPECT_DOUBLE_EQ(fit.restingFit.minExplained, 0.5);
  EXPECT_THROW(parseDetectorParams(R"({"resting_fit": {"min_explained": 1.5}})", "P.json"), Error);
  EXPECT_THROW(parseDetectorParams(R"({"resting_fit": {"enabled": 2}})", "P.json"), Error);
  // Bounded, so that a Cancel never waits for more than one object's faces.
  EXPECT_THROW(parseDetectorParams(R"({"resting_fit": {"turns": 1000}})", "P.json"), Error);
  EXPECT_THROW(parseDetectorParams(R"({"resting_fit": {"points": 100000}})", "P.json"), Error);
  // And the fits' twins and the tied scores: an older run is decided again as it was made.
  const DetectorParams old = storedRunParams(R"({"rules": {"r_nn": 1.5}})", "old run");
  EXPECT_EQ(old.restingFit.twins, 0);
  EXPECT_EQ(old.restingFit.roundTurns, 0);
  EXPECT_EQ(storedRunParams(now, "run").restingFit.roundTurns,
            DetectorParams{}.restingFit.roundTurns);
  EXPECT_GT(DetectorParams{}.restingFit.roundTurns, 1);
  // A can's turns are judged one by one, and a Cancel waits for them: bounded.
  EXPECT_THROW(parseDetectorParams(R"({"resting_fit": {"round_turns": 360}})", "P.json"), Error);
  EXPECT_EQ(old.rules.scoreTie, 0.0);
  EXPECT_EQ(storedRunParams(now, "run").restingFit.twins, DetectorParams{}.restingFit.twins);
  EXPECT_EQ(storedRunParams(now, "run").rules.scoreTie, DetectorParams{}.rules.scoreTie);
  EXPECT_GT(DetectorParams{}.rules.scoreTie, 0.0);
  EXPECT_DOUBLE_EQ(parseDetectorParams(R"({"rules": {"score_tie": 0.1}})", "P.json").rules.scoreTie,
                   0.1);
  EXPECT_THROW(parseDetectorParams(R"({"rules": {"score_tie": 2}})", "P.json"), Error);
}

}  // namespace
}  // namespace gts::detect
