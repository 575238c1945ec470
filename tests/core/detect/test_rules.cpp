// The rules that declare a detection without blending: the ratio test, the colour check and the
// half-of-the-scores rule, each with a declared and a rejected case.
#include <gtest/gtest.h>

#include <cmath>

#include "gts/detect/rules.h"
#include "gts/detect/verify.h"

namespace gts::detect {
namespace {

CandidateScores cand(int object, int ransac, int sift, int color, int shape) {
  return {object, ransac, {sift, color, shape}};
}

// The detector learns r_color from its models; here it is set.
RuleParams rules(double rColor = 0.3) {
  RuleParams p;
  p.rColor = rColor;
  return p;
}

RuleDecision decide(const std::vector<CandidateScores>& c, int colorFeatures) {
  return applyRules(c, colorFeatures, rules());
}

TEST(Rules, AClearWinnerIsDeclared) {
  const RuleDecision d = decide({cand(0, 90, 80, 70, 60), cand(1, 30, 20, 40, 50)}, 100);
  EXPECT_TRUE(d.declared);
  EXPECT_EQ(d.rule, Rule::Declared);
  EXPECT_EQ(d.object, 0);
  EXPECT_DOUBLE_EQ(d.ratio, 3.0);
  EXPECT_DOUBLE_EQ(d.colorRatio, 0.7);
  EXPECT_EQ(d.firstIn, 4);
  // Alone, with no runner-up, the ratio is infinite.
  EXPECT_TRUE(decide({cand(3, 40, 30, 50, 20)}, 100).declared);
}

TEST(Rules, RatioTestRejectsTwoObjectsThatFitAlike) {
  // 1.4 < 1.5: too close to call (the runner-up leads SIFT and shape, so the verification does
  // not tell them apart either); at exactly 1.5 it passes.
  RuleDecision d = decide({cand(0, 70, 80, 70, 60), cand(1, 50, 90, 40, 70)}, 100);
  EXPECT_FALSE(d.declared);
  EXPECT_EQ(d.rule, Rule::RatioTest);
  EXPECT_NE(d.reason.find("1.40"), std::string::npos) << d.reason;
  EXPECT_TRUE(decide({cand(0, 75, 80, 70, 60), cand(1, 50, 90, 40, 70)}, 100).declared);
}

TEST(Rules, ColourCheckRejectsAnotherFlavour) {
  // The pose fits by texture and shape, but the colour confirms only 20 % of the cluster.
  RuleDecision d = decide({cand(0, 90, 80, 20, 60), cand(1, 30, 20, 10, 10)}, 100);
  EXPECT_FALSE(d.declared);
  EXPECT_EQ(d.rule, Rule::ColorCheck);
  EXPECT_TRUE(
      applyRules({cand(0, 90, 80, 20, 60), cand(1, 30, 20, 10, 10)}, 100, rules(0.1)).declared);
}

// A figure just short of its threshold is shown with the decimals that tell them apart.
TEST(Rules, AFigureJustShortOfItsThresholdIsShownApartFromIt) {
  // 79.29 % of 1000 colour features against r_color 79.31 %.
  RuleDecision d = applyRules({cand(0, 90, 80, 793, 60)}, 1000, rules(0.7931));
  EXPECT_EQ(d.rule, Rule::ColorCheck);
  EXPECT_NE(d.reason.find("79.30 % of the cluster, not more than 79.31 %"), std::string::npos)
      << d.reason;
  // Far apart, one decimal still does.
  d = applyRules({cand(0, 90, 80, 200, 60)}, 1000, rules(0.7931));
  EXPECT_NE(d.reason.find("20.0 % of the cluster, not more than 79.3 %"), std::string::npos)
      << d.reason;
  // The ratio test likewise: 1.4995 against 1.5.
  d = applyRules({cand(0, 2999, 80, 700, 60), cand(1, 2000, 90, 400, 70)}, 1000, rules());
  EXPECT_EQ(d.rule, Rule::RatioTest);
  EXPECT_NE(d.reason.find("1.4995 is below 1.5000"), std::string::npos) << d.reason;
}

TEST(Rules, ALookAlikeThatColourRulesOutIsNoRival) {
  // Same shape and print in another colour: RANSAC scores 80 and 70 (ratio 1.14), but the
  // look-alike's colour confirms 10 % of the cluster. The right flavour is declared.
  RuleDecision d = decide({cand(0, 80, 90, 95, 90), cand(1, 70, 88, 10, 90)}, 100);
  EXPECT_TRUE(d.declared) << d.reason;
  EXPECT_EQ(d.object, 0);
  EXPECT_TRUE(std::isinf(d.ratio));
  // The look-alike fitting best by RANSAC does not hide the right one behind it.
  d = decide({cand(1, 80, 88, 10, 90), cand(0, 70, 90, 95, 90)}, 100);
  EXPECT_TRUE(d.declared) << d.reason;
  EXPECT_EQ(d.object, 0);
  // Two candidates colour cannot tell apart are still rivals for the ratio test.
  d = decide({cand(0, 80, 90, 95, 90), cand(1, 70, 92, 90, 91)}, 100);
  EXPECT_EQ(d.rule, Rule::RatioTest);
}

TEST(Rules, TheColourRatioCountsWhatThePosePutsOnTheObject) {
  // Two touching objects clustered as one: the pose puts 50 of the 100 colour features on the
  // object and colour confirms 45 of them (90 %), though only 45 % of the cluster.
  CandidateScores merged = cand(0, 90, 80, 45, 60);
  merged.colorOnSurface = 50;
  RuleDecision d = applyRules({merged}, 100, rules(0.8));
  EXPECT_TRUE(d.declared) << d.reason;
  EXPECT_DOUBLE_EQ(d.colorRatio, 0.9);
  // A pose that explains a sliver of the cluster is judged on at least half of it.
  CandidateScores sliver = cand(0, 90, 80, 10, 60);
  sliver.colorOnSurface = 10;
  d = applyRules({sliver}, 100, rules(0.8));
  EXPECT_EQ(d.rule, Rule::ColorCheck);
  EXPECT_DOUBLE_EQ(d.colorRatio, 0.2);
  EXPECT_DOUBLE_EQ(colorShare(45, 50, 100), 0.9);
  EXPECT_DOUBLE_EQ(colorShare(10, 10, 100), 0.2);
  EXPECT_DOUBLE_EQ(colorShare(0, 0, 0), 0.0);
}

TEST(Rules, TheBestMustLeadAtLeastHalfOfTheScores) {
  // Best by RANSAC only; the runner-up leads SIFT, colour and shape.
  RuleDecision d = decide({cand(0, 90, 10, 40, 10), cand(1, 30, 80, 90, 60)}, 100);
  EXPECT_FALSE(d.declared);
  EXPECT_EQ(d.rule, Rule::HalfOfScores);
  EXPECT_EQ(d.firstIn, 1);
  // Leading RANSAC and colour: two of four is half.
  d = decide({cand(0, 90, 10, 95, 10), cand(1, 30, 80, 90, 60)}, 100);
  EXPECT_TRUE(d.declared);
  EXPECT_EQ(d.firstIn, 2);
}

// The SIFT and shape verification scores count the features a pose confirms, nearly all of the
// cluster's for any pose that covers it: a candidate a feature or two behind is tied for first.
// On the default dataset the right candidate, the only one the colour check let through, lost
// SIFT by 76 to 77 and was turned down by the half-of-scores rule.
TEST(Rules, ScoresAFewFeaturesApartAreTiedForFirst) {
  // Colour alone leads; SIFT 76 against the rival's 77 (1.3 % behind).
  const std::vector<CandidateScores> c{cand(0, 13, 76, 72, 50), cand(1, 15, 77, 0, 68)};
  RuleDecision d = decide(c, 77);
  EXPECT_TRUE(d.declared) << d.reason;
  EXPECT_EQ(d.object, 0);
  EXPECT_EQ(d.firstIn, 2);
  // Exact ties only: first in colour alone, not half.
  RuleParams exact = rules();
  exact.scoreTie = 0;
  d = applyRules(c, 77, exact);
  EXPECT_FALSE(d.declared);
  EXPECT_EQ(d.rule, Rule::HalfOfScores);
  EXPECT_EQ(d.firstIn, 1);
  // Further behind than the tie (76 against 81, 6 %) is behind.
  d = decide({cand(0, 13, 76, 72, 50), cand(1, 15, 81, 0, 68)}, 77);
  EXPECT_FALSE(d.declared);
  EXPECT_EQ(d.firstIn, 1);
}

// Few texture cues: RANSAC scores low and alike fail the ratio test, but a plausible candidate
// that leads three of the four scores is declared; leading two is not enough, and a candidate
// the colour check rules out never is.
TEST(Rules, LeadingThreeScoresOutweighsTheRatioTest) {
  // Object 1 is ahead in SIFT, colour and shape; RANSAC gives 20 and 19 (ratio 1.05).
  RuleDecision d = decide(
      {cand(0, 20, 129, 80, 125), cand(1, 19, 165, 95, 163), cand(2, 15, 158, 10, 126)}, 100);
  EXPECT_TRUE(d.declared) << d.reason;
  EXPECT_EQ(d.object, 1);
  EXPECT_EQ(d.passedOver, 0);  // the RANSAC-best, whose pose the detector refines too
  EXPECT_EQ(d.firstIn, 3);
  EXPECT_NE(d.reason.find("outweighs the ratio test (1.05 below 1.50)"), std::string::npos)
      << d.reason;
  // A clear RANSAC winner is not overruled by a candidate leading the verification scores.
  d = decide({cand(0, 90, 10, 40, 10), cand(1, 30, 80, 90, 60)}, 100);
  EXPECT_EQ(d.rule, Rule::HalfOfScores);
  // Leading two (colour and shape) only: the ratio test stands.
  d = decide({cand(0, 20, 170, 80, 125), cand(1, 19, 165, 95, 163)}, 100);
  EXPECT_FALSE(d.declared);
  EXPECT_EQ(d.rule, Rule::RatioTest);
  // The leader fails the colour check (20 % of the cluster): not plausible, not declared.
  d = decide({cand(0, 20, 129, 40, 125), cand(1, 19, 165, 20, 163), cand(2, 18, 100, 60, 100)},
             100);
  EXPECT_FALSE(d.declared);
  // Turned off.
  RuleParams off = rules();
  off.leadOverRatio = 5;
  EXPECT_FALSE(
      applyRules({cand(0, 20, 129, 80, 125), cand(1, 19, 165, 95, 163)}, 100, off).declared);
}

TEST(Rules, NothingToDeclare) {
  EXPECT_EQ(decide({}, 100).rule, Rule::NoCandidate);
  EXPECT_EQ(decide({cand(0, 3, 3, 90, 3)}, 100).rule, Rule::TooFewInliers);
  EXPECT_EQ(decide({cand(0, 3, 3, 3, 3)}, 100).rule, Rule::ColorCheck);
}

// A plain can gives RANSAC nothing to count; a resting fit placed it by its shape. The fit needs
// no RANSAC consensus, but the colour check and the half-of-scores rule still judge it.
TEST(Rules, AFitNeedsNoRansacConsensus) {
  auto fitted = [](CandidateScores c) {
    c.restingFit = true;
    return c;
  };
  const RuleDecision d = decide({fitted(cand(0, 0, 40, 90, 50)), cand(1, 3, 10, 20, 20)}, 100);
  EXPECT_TRUE(d.declared) << d.reason;
  EXPECT_EQ(d.object, 0);
  // Not fitted: too few inliers.
  EXPECT_EQ(decide({cand(0, 0, 40, 90, 50), cand(1, 3, 10, 20, 20)}, 100).rule,
            Rule::TooFewInliers);
  // Fitted, but its colour is not the object's.
  EXPECT_EQ(decide({fitted(cand(0, 0, 40, 20, 50))}, 100).rule, Rule::ColorCheck);
  // Fitted and plausible, but first only in the colour score.
  EXPECT_EQ(decide({fitted(cand(0, 0, 5, 90, 5)), cand(1, 3, 10, 20, 20)}, 100).rule,
            Rule::HalfOfScores);
}

}  // namespace
}  // namespace gts::detect
