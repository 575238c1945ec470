// The rules that declare a detection without blending: the ratio test, the colour check and the
// half-of-the-scores rule, each with a declared and a rejected case.
#include <gtest/gtest.h>

#include "gts/detect/rules.h"

namespace gts::detect {
namespace {

CandidateScores cand(int object, int ransac, int sift, int color, int shape) {
  return {object, ransac, {sift, color, shape}};
}

TEST(Rules, AClearWinnerIsDeclared) {
  const RuleDecision d = applyRules({cand(0, 90, 80, 70, 60), cand(1, 30, 20, 10, 50)}, 100);
  EXPECT_TRUE(d.declared);
  EXPECT_EQ(d.rule, Rule::Declared);
  EXPECT_EQ(d.object, 0);
  EXPECT_DOUBLE_EQ(d.ratio, 3.0);
  EXPECT_DOUBLE_EQ(d.colorRatio, 0.7);
  EXPECT_EQ(d.firstIn, 4);
  // Alone, with no runner-up, the ratio is infinite.
  EXPECT_TRUE(applyRules({cand(3, 40, 30, 50, 20)}, 100).declared);
}

TEST(Rules, RatioTestRejectsTwoObjectsThatFitAlike) {
  // 1.4 < 1.5: too close to call; at exactly 1.5 it passes.
  RuleDecision d = applyRules({cand(0, 70, 80, 70, 60), cand(1, 50, 20, 10, 10)}, 100);
  EXPECT_FALSE(d.declared);
  EXPECT_EQ(d.rule, Rule::RatioTest);
  EXPECT_NE(d.reason.find("1.40"), std::string::npos) << d.reason;
  EXPECT_TRUE(applyRules({cand(0, 75, 80, 70, 60), cand(1, 50, 20, 10, 10)}, 100).declared);
}

TEST(Rules, ColourCheckRejectsAnotherFlavour) {
  // The pose fits by texture and shape, but the colour confirms only 20 % of the cluster.
  RuleDecision d = applyRules({cand(0, 90, 80, 20, 60), cand(1, 30, 20, 10, 10)}, 100);
  EXPECT_FALSE(d.declared);
  EXPECT_EQ(d.rule, Rule::ColorCheck);
  RuleParams lenient;
  lenient.rColor = 0.1;
  EXPECT_TRUE(
      applyRules({cand(0, 90, 80, 20, 60), cand(1, 30, 20, 10, 10)}, 100, lenient).declared);
}

TEST(Rules, TheBestMustLeadAtLeastHalfOfTheScores) {
  // Best by RANSAC only; the runner-up leads SIFT, colour and shape.
  RuleDecision d = applyRules({cand(0, 90, 10, 40, 10), cand(1, 30, 80, 90, 60)}, 100);
  EXPECT_FALSE(d.declared);
  EXPECT_EQ(d.rule, Rule::HalfOfScores);
  EXPECT_EQ(d.firstIn, 1);
  // Leading RANSAC and colour: two of four is half.
  d = applyRules({cand(0, 90, 10, 95, 10), cand(1, 30, 80, 90, 60)}, 100);
  EXPECT_TRUE(d.declared);
  EXPECT_EQ(d.firstIn, 2);
}

TEST(Rules, NothingToDeclare) {
  EXPECT_EQ(applyRules({}, 100).rule, Rule::NoCandidate);
  EXPECT_EQ(applyRules({cand(0, 3, 3, 3, 3)}, 100).rule, Rule::TooFewInliers);
}

}  // namespace
}  // namespace gts::detect
