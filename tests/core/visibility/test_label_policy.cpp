// The label policy's bands, Manual labels surviving a recompute, and the review decision.
#include <gtest/gtest.h>

#include "gts/common/error.h"
#include "gts/visibility/label_policy.h"
#include "gts/visibility/review.h"
#include "gts/visibility/sensitivity.h"

namespace gts {
namespace {

TEST(LabelPolicy, DefaultBandsAreTheGeneratorsPolicy) {
  const LabelPolicy p;
  EXPECT_EQ(p.labelFor(0.0), VisibilityLabel::FullyOccluded);
  EXPECT_EQ(p.labelFor(0.0099), VisibilityLabel::FullyOccluded);
  EXPECT_EQ(p.labelFor(0.01), VisibilityLabel::Partial);
  EXPECT_EQ(p.labelFor(0.5), VisibilityLabel::Partial);
  EXPECT_EQ(p.labelFor(0.9499), VisibilityLabel::Partial);
  EXPECT_EQ(p.labelFor(0.95), VisibilityLabel::Visible);
  EXPECT_EQ(p.labelFor(1.0), VisibilityLabel::Visible);
  EXPECT_FALSE(p.inWillow20(0.1999));
  EXPECT_TRUE(p.inWillow20(0.2));
}

TEST(LabelPolicy, IgnoreBandAndCustomThresholds) {
  LabelPolicy p;
  p.ignore = LabelPolicy::Band{0.01, 0.05};
  p.partialBelow = 0.9;
  EXPECT_EQ(p.labelFor(0.005), VisibilityLabel::FullyOccluded) << "checked before the band";
  EXPECT_EQ(p.labelFor(0.01), VisibilityLabel::Ignore);
  EXPECT_EQ(p.labelFor(0.049), VisibilityLabel::Ignore);
  EXPECT_EQ(p.labelFor(0.05), VisibilityLabel::Partial);
  EXPECT_EQ(p.labelFor(0.92), VisibilityLabel::Visible);
  EXPECT_NO_THROW(p.validate());
  p.ignore = LabelPolicy::Band{0.3, 0.2};
  EXPECT_THROW(p.validate(), Error);
  p.ignore.reset();
  p.fullyOccludedBelow = 0.96;
  EXPECT_THROW(p.validate(), Error);
  p = LabelPolicy{};
  p.reviewMargin = -0.1;
  EXPECT_THROW(p.validate(), Error);
}

TEST(LabelPolicy, ApplySetsAutoButNeverOverwritesManual) {
  const LabelPolicy p;
  GtInstance source;
  source.label = VisibilityLabel::Visible;
  source.provenance = Provenance::Source;
  EXPECT_TRUE(applyPolicy(source, 0.004, p));
  EXPECT_EQ(source.label, VisibilityLabel::FullyOccluded);
  EXPECT_EQ(source.provenance, Provenance::Auto);
  EXPECT_DOUBLE_EQ(*source.visibleFraction, 0.004);
  // A recompute replaces an earlier auto label...
  EXPECT_TRUE(applyPolicy(source, 0.5, p));
  EXPECT_EQ(source.label, VisibilityLabel::Partial);
  // ...but never a user's choice, whatever the fraction.
  GtInstance manual;
  manual.label = VisibilityLabel::Ignore;
  manual.provenance = Provenance::Manual;
  manual.visibleFraction = 0.3;
  EXPECT_FALSE(applyPolicy(manual, 1.0, p));
  EXPECT_EQ(manual.label, VisibilityLabel::Ignore);
  EXPECT_EQ(manual.provenance, Provenance::Manual);
  EXPECT_DOUBLE_EQ(*manual.visibleFraction, 0.3);
}

TEST(LabelPolicy, NearThresholds) {
  LabelPolicy p;
  EXPECT_FALSE(p.nearThreshold(0.93)) << "no margin by default";
  p.reviewMargin = 0.03;
  std::string why;
  EXPECT_TRUE(p.nearThreshold(0.93, &why));
  EXPECT_NE(why.find("0.95"), std::string::npos) << why;
  EXPECT_TRUE(p.nearThreshold(0.21, &why));
  EXPECT_NE(why.find("Willow-20"), std::string::npos) << why;
  EXPECT_TRUE(p.nearThreshold(0.012)) << "within half of the 1 % threshold";
  EXPECT_FALSE(p.nearThreshold(0.0)) << "an exact zero is not near 1 %";
  EXPECT_FALSE(p.nearThreshold(0.02));
  EXPECT_FALSE(p.nearThreshold(0.5));
  EXPECT_FALSE(p.nearThreshold(1.0));
}

// The flags mark what the measurement leaves open (review.h).
TEST(Review, WhatTheMeasurementLeavesOpenNeedsReview) {
  const LabelPolicy p;
  // Measured visible on half of it, little without depth: nothing to review.
  ReviewDecision r = reviewInstance(0.55, {0.5, 0.1, 0.01, 0.02, 0.01}, p);
  EXPECT_FALSE(r.needsReview);
  EXPECT_TRUE(r.reason.empty());
  // Nothing measured visible, 3 % without depth: fully occluded or not is open (the labeller's
  // typical miss: an object exactly 0 % visible computed at 1-6 %).
  r = reviewInstance(0.02, {0.0, 0.03, 0.0, 0.0, 0.0}, p);
  EXPECT_TRUE(r.needsReview);
  EXPECT_NE(r.reason.find("fully occluded or not depends on the 3.0 %"), std::string::npos)
      << r.reason;
  // Clearly visible, but 5 % judged hidden and 4 % decided on thin evidence: it may be between
  // 68 % and 75 % visible, more than a label can bear.
  r = reviewInstance(0.7, {0.6, 0.2, 0.04, 0.0, 0.05}, p);
  EXPECT_TRUE(r.needsReview);
  EXPECT_NE(r.reason.find("between 68.0 % and 75.0 % visible"), std::string::npos) << r.reason;
  // As much in the projector's shadow counts half: 67.5-70 %, a narrow range.
  EXPECT_FALSE(reviewInstance(0.7, {0.6, 0.2, 0.0, 0.05, 0.0}, p).needsReview);
  // A narrow range across the Willow-20 threshold.
  r = reviewInstance(0.21, {0.15, 0.1, 0.04, 0.0, 0.0}, p);
  EXPECT_TRUE(r.needsReview);
  EXPECT_NE(r.reason.find("(Willow-20 or not)"), std::string::npos) << r.reason;
  // Near a threshold counts only with a margin.
  EXPECT_FALSE(reviewInstance(0.19, {0.19, 0.0, 0.0}, p).needsReview);
  LabelPolicy withMargin;
  withMargin.reviewMargin = 0.03;
  r = reviewInstance(0.19, {0.19, 0.0, 0.0}, withMargin);
  EXPECT_TRUE(r.needsReview);
  EXPECT_NE(r.reason.find("within"), std::string::npos) << r.reason;
}

TEST(Review, LabelErrorsAreWhatTheExportsDependOn) {
  const LabelPolicy p;
  EXPECT_TRUE(isLabelError(0.0, 0.02, p));   // fully occluded or not
  EXPECT_TRUE(isLabelError(0.19, 0.21, p));  // Willow-20
  EXPECT_TRUE(isLabelError(0.6, 0.66, p));   // more than 0.05 off
  EXPECT_FALSE(isLabelError(0.6, 0.64, p));
  EXPECT_FALSE(isLabelError(0.94, 0.96, p));  // partial vs visible: no exported set depends on it
}

// A manual label the measurement contradicts: two answers for one object.
TEST(Review, ManualLabelContradictedByTheComputedFraction) {
  const LabelPolicy p;
  GtInstance g;
  g.label = VisibilityLabel::FullyOccluded;
  g.provenance = Provenance::Manual;
  const std::string why = manualLabelContradiction(g, 0.035, p);
  EXPECT_NE(why.find("manual label fully_occluded but 3.5 % is computed visible"),
            std::string::npos)
      << why;
  EXPECT_TRUE(manualLabelContradiction(g, 0.005, p).empty());
  g.provenance = Provenance::Auto;  // the labeller's own label is not a contradiction
  EXPECT_TRUE(manualLabelContradiction(g, 0.035, p).empty());
  g.provenance = Provenance::Manual;
  g.label = VisibilityLabel::Ignore;  // "ignore" says nothing about visibility
  EXPECT_TRUE(manualLabelContradiction(g, 0.5, p).empty());
}

}  // namespace
}  // namespace gts
