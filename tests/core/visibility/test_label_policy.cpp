// The label policy's bands, Manual labels surviving a recompute, and the review decision.
#include <gtest/gtest.h>

#include "gts/common/error.h"
#include "gts/visibility/label_policy.h"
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
  const LabelPolicy p;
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

TEST(Review, LabelChangingAcrossDeltasOrNearAThresholdNeedsReview) {
  const LabelPolicy p;
  const std::vector<double> deltas = defaultSensitivityDeltas();
  // Steady and far from every threshold: no review.
  ReviewDecision r = reviewInstance(0.6, deltas, {0.58, 0.6, 0.6, 0.61}, p);
  EXPECT_FALSE(r.needsReview);
  EXPECT_TRUE(r.reason.empty());
  // Partial at 5 mm, Visible from 10 mm: the label depends on delta.
  r = reviewInstance(0.99, deltas, {0.90, 0.97, 0.99, 1.0}, p);
  EXPECT_TRUE(r.needsReview);
  EXPECT_NE(r.reason.find("partial at 5 mm but visible at 10 mm"), std::string::npos) << r.reason;
  // In Willow-20 at 25 mm only.
  r = reviewInstance(0.1, deltas, {0.1, 0.1, 0.1, 0.3}, p);
  EXPECT_TRUE(r.needsReview);
  EXPECT_NE(r.reason.find("Willow-20"), std::string::npos) << r.reason;
  // Steady, but within the margin of the Willow-20 threshold.
  r = reviewInstance(0.19, deltas, {0.19, 0.19, 0.19, 0.19}, p);
  EXPECT_TRUE(r.needsReview);
  EXPECT_NE(r.reason.find("within"), std::string::npos) << r.reason;
  EXPECT_THROW(reviewInstance(0.5, deltas, {0.5}, p), Error);
}

}  // namespace
}  // namespace gts
