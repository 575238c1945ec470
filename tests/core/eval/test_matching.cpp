// Matching detections to ground truth in one view: perturbed ground truth, greedy order,
// duplicates, label sets (Vis, Twenty, Ignore), thresholds, tolerances and the counts.
#include <gtest/gtest.h>

#include <ostream>

#include "gts/common/error.h"
#include "gts/eval/matching.h"

namespace gts {

// Readable failure messages for Counts comparisons.
inline void PrintTo(const Counts& c, std::ostream* os) {
  *os << "{TP " << c.truePositives << ", FP " << c.falsePositives << ", FN " << c.falseNegatives
      << ", ignored " << c.ignored << ", not declared " << c.notDeclared << "}";
}

namespace {

GtInstance gt(int object, const Eigen::Vector3d& t,
              VisibilityLabel label = VisibilityLabel::Visible,
              std::optional<double> fraction = std::nullopt) {
  GtInstance g;
  g.objectId = object;
  g.pose.translation() = t;
  g.label = label;
  g.visibleFraction = fraction;
  return g;
}

Hypothesis hyp(int object, const Eigen::Isometry3d& pose, double score) {
  Hypothesis h;
  h.objectId = object;
  h.pose = pose;
  h.score = score;
  return h;
}

Hypothesis hypAt(const GtInstance& g, double score, const Eigen::Vector3d& offset = {0, 0, 0}) {
  Eigen::Isometry3d p = g.pose;
  p.translation() += offset;
  return hyp(g.objectId, p, score);
}

// Six objects on a table, 1 m in front of the camera, 15 cm apart.
std::vector<GtInstance> table() {
  std::vector<GtInstance> v;
  for (int i = 0; i < 6; ++i)
    v.push_back(gt(i + 1, {-0.4 + 0.15 * i, 0.1, 1.0}));
  v[2].pose.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitY()).matrix();
  return v;
}

TEST(Matching, PerturbedGroundTruthGivesTheExpectedCounts) {
  const auto g = table();
  std::vector<Hypothesis> h;
  h.push_back(hypAt(g[0], 0.9));                          // exact -> TP
  h.push_back(hypAt(g[1], 0.8, {0.001, -0.002, 0.003}));  // within 3 cm -> TP
  h.push_back(hypAt(g[2], 0.7));                          // exact, rotated -> TP
  h.push_back(hypAt(g[3], 0.6, {0.0, 0.0, 0.10}));        // 10 cm off -> FP + FN
  h.push_back(hyp(g[5].objectId, g[4].pose, 0.5));        // objects 5 and 6 swapped:
  h.push_back(hyp(g[4].objectId, g[5].pose, 0.4));        //   FP + FN each
  auto withMissed = g;
  withMissed.push_back(gt(7, {0.5, -0.1, 1.2}));  // removed from the results -> FN

  const ViewMatch m = matchView(withMissed, h, MatchOptions{}, LabelSet::Original);
  using S = HypothesisStatus;
  const std::vector<S> expected = {S::TruePositive,  S::TruePositive,  S::TruePositive,
                                   S::FalsePositive, S::FalsePositive, S::FalsePositive};
  for (std::size_t i = 0; i < h.size(); ++i)
    EXPECT_EQ(m.hypotheses[i].status, expected[i]) << "hypothesis " << i;
  EXPECT_EQ(m.hypotheses[0].matchedGt, 0);
  EXPECT_EQ(m.hypotheses[1].matchedGt, 1);
  EXPECT_NEAR(m.hypotheses[1].translationError, std::sqrt(14.0) * 1e-3, 1e-12);

  EXPECT_EQ(m.hypotheses[3].matchedGt, -1);
  EXPECT_EQ(m.hypotheses[3].nearestGt, 3) << "the FP still says which object it was near";
  EXPECT_NEAR(m.hypotheses[3].translationError, 0.10, 1e-12);
  EXPECT_EQ(m.hypotheses[4].nearestGt, 5);

  for (int i : {0, 1, 2})
    EXPECT_EQ(m.instances[i].status, GtStatus::Detected);
  for (int i : {3, 4, 5, 6})
    EXPECT_EQ(m.instances[i].status, GtStatus::Missed);
  EXPECT_EQ(m.instances[2].hypothesis, 2);

  EXPECT_EQ(m.counts.truePositives, 3);
  EXPECT_EQ(m.counts.falsePositives, 3);
  EXPECT_EQ(m.counts.falseNegatives, 4);
  EXPECT_DOUBLE_EQ(m.counts.precision(), 0.5);
  EXPECT_DOUBLE_EQ(m.counts.recall(), 3.0 / 7.0);
  EXPECT_DOUBLE_EQ(m.counts.f1(), 6.0 / 13.0);
}

TEST(Matching, GreedyByScoreMakesTheLowerDuplicateAFalsePositive) {
  const std::vector<GtInstance> g = {gt(1, {0, 0, 1})};
  // The lower-scored hypothesis is the closer one, and comes first: score decides, not order
  // or distance.
  const std::vector<Hypothesis> h = {hypAt(g[0], 0.4, {0.001, 0, 0}),
                                     hypAt(g[0], 0.9, {0.02, 0, 0})};
  const ViewMatch m = matchView(g, h, MatchOptions{}, LabelSet::Original);
  EXPECT_EQ(m.hypotheses[1].status, HypothesisStatus::TruePositive);
  EXPECT_EQ(m.hypotheses[0].status, HypothesisStatus::FalsePositive);
  EXPECT_EQ(m.hypotheses[0].nearestGt, 0);
  EXPECT_EQ(m.instances[0].hypothesis, 1);
  EXPECT_EQ(m.counts.truePositives, 1);
  EXPECT_EQ(m.counts.falsePositives, 1);
  EXPECT_EQ(m.counts.falseNegatives, 0);
}

TEST(Matching, EachHypothesisTakesTheClosestFreeInstance) {
  // Two instances of one object, 4 cm apart; tolerance 3 cm covers both from a point between.
  const std::vector<GtInstance> g = {gt(1, {0, 0, 1}), gt(1, {0.04, 0, 1})};
  const std::vector<Hypothesis> h = {hypAt(g[0], 0.9, {0.025, 0, 0}),   // closer to g[1]
                                     hypAt(g[0], 0.5, {0.005, 0, 0})};  // then takes g[0]
  const ViewMatch m = matchView(g, h, MatchOptions{}, LabelSet::Original);
  EXPECT_EQ(m.hypotheses[0].matchedGt, 1);
  EXPECT_EQ(m.hypotheses[1].matchedGt, 0);
  EXPECT_EQ(m.counts.truePositives, 2);
}

TEST(Matching, WillowVisTreatsFullyOccludedObjectsAsAbsent) {
  // push_back rather than a braced list: GCC 12 warns falsely (maybe-uninitialized) when it
  // copies GtInstance out of an initializer_list.
  std::vector<GtInstance> g;
  g.push_back(gt(1, {0, 0, 1}, VisibilityLabel::FullyOccluded));
  g.push_back(gt(2, {0.2, 0, 1}, VisibilityLabel::Unknown, 0.0));  // computed: nothing visible
  g.push_back(gt(3, {0.4, 0, 1}, VisibilityLabel::Partial, 0.0));  // user: partly visible
  g.push_back(gt(4, {0.6, 0, 1}, VisibilityLabel::Unknown));       // nothing known: counts
  const std::vector<Hypothesis> h = {hypAt(g[0], 0.9), hypAt(g[2], 0.8)};

  const ViewMatch orig = matchView(g, h, MatchOptions{}, LabelSet::Original);
  EXPECT_EQ(orig.counts.truePositives, 2);
  EXPECT_EQ(orig.counts.falseNegatives, 2);

  const ViewMatch vis = matchView(g, h, MatchOptions{}, LabelSet::Vis);
  EXPECT_EQ(vis.instances[0].role, GtRole::Absent);
  EXPECT_EQ(vis.instances[1].role, GtRole::Absent);
  EXPECT_EQ(vis.instances[2].role, GtRole::Counted);
  EXPECT_EQ(vis.instances[3].role, GtRole::Counted);
  EXPECT_EQ(vis.instances[0].status, GtStatus::NotCounted);
  EXPECT_EQ(vis.hypotheses[0].status, HypothesisStatus::FalsePositive)
      << "an object absent from the labels cannot be detected";
  EXPECT_EQ(vis.hypotheses[0].nearestGt, 0);
  EXPECT_EQ(vis.hypotheses[1].status, HypothesisStatus::TruePositive);
  EXPECT_EQ(vis.counts.truePositives, 1);
  EXPECT_EQ(vis.counts.falsePositives, 1);
  EXPECT_EQ(vis.counts.falseNegatives, 1);
}

TEST(Matching, WillowTwentyIgnoresDetectionsOfBarelyVisibleObjects) {
  std::vector<GtInstance> g;
  g.push_back(gt(1, {0, 0, 1}, VisibilityLabel::Partial, 0.1));     // below 20 %: don't care
  g.push_back(gt(2, {0.2, 0, 1}, VisibilityLabel::Partial, 0.15));  // below, undetected: no miss
  g.push_back(gt(3, {0.4, 0, 1}, VisibilityLabel::Partial, 0.2));   // exactly 20 %: counts
  g.push_back(gt(4, {0.6, 0, 1}, VisibilityLabel::Partial));        // unknown fraction: counts
  g.push_back(gt(5, {0.8, 0, 1}, VisibilityLabel::FullyOccluded, 0.0));
  const std::vector<Hypothesis> h = {hypAt(g[0], 0.9), hypAt(g[2], 0.8), hypAt(g[4], 0.7),
                                     hypAt(g[0], 0.6, {0.01, 0, 0})};
  const ViewMatch m = matchView(g, h, MatchOptions{}, LabelSet::Twenty);
  EXPECT_EQ(m.instances[0].role, GtRole::DontCare);
  EXPECT_EQ(m.instances[1].role, GtRole::DontCare);
  EXPECT_EQ(m.instances[2].role, GtRole::Counted);
  EXPECT_EQ(m.instances[3].role, GtRole::Counted);
  EXPECT_EQ(m.instances[4].role, GtRole::DontCare) << "0 % is below 20 % too (Table IX)";

  EXPECT_EQ(m.hypotheses[0].status, HypothesisStatus::Ignored);
  EXPECT_EQ(m.hypotheses[0].matchedGt, 0);
  EXPECT_EQ(m.hypotheses[1].status, HypothesisStatus::TruePositive);
  EXPECT_EQ(m.hypotheses[2].status, HypothesisStatus::Ignored)
      << "a detection of a fully occluded object is neither TP nor FP under the 20 labels";
  EXPECT_EQ(m.hypotheses[3].status, HypothesisStatus::FalsePositive) << "a duplicate";
  EXPECT_EQ(m.instances[1].status, GtStatus::NotCounted);
  EXPECT_EQ(m.counts.truePositives, 1);
  EXPECT_EQ(m.counts.falsePositives, 1);
  EXPECT_EQ(m.counts.falseNegatives, 1);
  EXPECT_EQ(m.counts.ignored, 2);

  MatchOptions lower;
  lower.minVisibleFraction = 0.1;
  EXPECT_EQ(gtRole(g[0], LabelSet::Twenty, lower), GtRole::Counted);
  EXPECT_EQ(gtRole(g[0], LabelSet::Vis), GtRole::Counted);
}

TEST(Matching, IgnoreLabelIsDontCareInEveryLabelSet) {
  const std::vector<GtInstance> g = {gt(1, {0, 0, 1}, VisibilityLabel::Ignore, 0.9),
                                     gt(2, {0.2, 0, 1}, VisibilityLabel::Ignore)};
  const std::vector<Hypothesis> h = {hypAt(g[0], 0.9)};
  for (LabelSet s : {LabelSet::Original, LabelSet::Vis, LabelSet::Twenty}) {
    const ViewMatch m = matchView(g, h, MatchOptions{}, s);
    EXPECT_EQ(m.hypotheses[0].status, HypothesisStatus::Ignored) << toString(s);
    EXPECT_EQ(m.instances[1].status, GtStatus::NotCounted) << toString(s);
    EXPECT_EQ(m.counts, (Counts{0, 0, 0, 1, 0})) << toString(s);
  }
}

TEST(Matching, MinScoreAndDeclaredDecideWhatIsEvaluated) {
  const std::vector<GtInstance> g = {gt(1, {0, 0, 1}), gt(2, {0.2, 0, 1}), gt(3, {0.4, 0, 1})};
  std::vector<Hypothesis> h = {hypAt(g[0], 0.9), hypAt(g[1], 0.3), hypAt(g[2], 0.95)};
  h[2].declared = false;
  MatchOptions o;
  o.minScore = 0.5;
  const ViewMatch m = matchView(g, h, o, LabelSet::Original);
  EXPECT_EQ(m.hypotheses[0].status, HypothesisStatus::TruePositive);
  EXPECT_EQ(m.hypotheses[1].status, HypothesisStatus::NotDeclared);
  EXPECT_EQ(m.hypotheses[2].status, HypothesisStatus::NotDeclared);
  EXPECT_EQ(m.hypotheses[1].nearestGt, 1) << "says it would have been right";
  EXPECT_EQ(m.hypotheses[1].matchedGt, -1);
  EXPECT_EQ(m.counts, (Counts{1, 0, 2, 0, 2}));

  o.minScore = 0.9;  // the threshold itself is declared
  EXPECT_EQ(matchView(g, h, o, LabelSet::Original).counts.truePositives, 1);
}

TEST(Matching, ToleranceUsesTheModelCentreAndOptionalRotation) {
  // The model origin is 10 cm from the object's centre; a 20 degree error moves the centre by
  // ~3.5 cm but the origin not at all.
  GtInstance g = gt(1, {0, 0, 1});
  Eigen::Isometry3d p = g.pose;
  p.linear() = Eigen::AngleAxisd(20.0 * M_PI / 180.0, Eigen::Vector3d::UnitZ()).matrix();
  const std::vector<Hypothesis> h = {hyp(1, p, 1.0)};

  MatchOptions o;
  EXPECT_EQ(matchView({g}, h, o, LabelSet::Original).counts.truePositives, 1);
  EXPECT_NEAR(matchView({g}, h, o, LabelSet::Original).hypotheses[0].rotationError,
              20.0 * M_PI / 180.0, 1e-12);

  o.modelCentres[1] = Eigen::Vector3d(0.1, 0, 0);
  const ViewMatch centred = matchView({g}, h, o, LabelSet::Original);
  EXPECT_EQ(centred.hypotheses[0].status, HypothesisStatus::FalsePositive);
  EXPECT_NEAR(centred.hypotheses[0].translationError, 2 * 0.1 * std::sin(10.0 * M_PI / 180.0),
              1e-12);

  MatchOptions strict;
  strict.rotationTolerance = 15.0 * M_PI / 180.0;
  EXPECT_EQ(matchView({g}, h, strict, LabelSet::Original).counts.falsePositives, 1);
  strict.rotationTolerance = 25.0 * M_PI / 180.0;
  EXPECT_EQ(matchView({g}, h, strict, LabelSet::Original).counts.truePositives, 1);
}

TEST(Matching, NonFiniteHypothesisIsAFalsePositive) {
  const std::vector<GtInstance> g = {gt(1, {0, 0, 1})};
  Hypothesis h = hypAt(g[0], 1.0);
  h.pose.translation().x() = std::numeric_limits<double>::quiet_NaN();
  const ViewMatch m = matchView(g, {h}, MatchOptions{}, LabelSet::Original);
  EXPECT_EQ(m.counts, (Counts{0, 1, 1, 0, 0}));
}

TEST(Counts, PrecisionRecallAndFAreExact) {
  const Counts c{3, 1, 2, 5, 7};
  EXPECT_DOUBLE_EQ(c.precision(), 0.75);
  EXPECT_DOUBLE_EQ(c.recall(), 0.6);
  EXPECT_DOUBLE_EQ(c.f1(), 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(c.f1(), 2 * c.precision() * c.recall() / (c.precision() + c.recall()));
  EXPECT_EQ(c + c, (Counts{6, 2, 4, 10, 14}));
}

TEST(Counts, ZeroOverZeroCases) {
  EXPECT_DOUBLE_EQ(Counts{}.precision(), 1.0);
  EXPECT_DOUBLE_EQ(Counts{}.recall(), 1.0);
  EXPECT_DOUBLE_EQ(Counts{}.f1(), 1.0) << "nothing to find and nothing claimed";
  const Counts missedAll{0, 0, 4, 0, 0};
  EXPECT_DOUBLE_EQ(missedAll.precision(), 1.0);
  EXPECT_DOUBLE_EQ(missedAll.recall(), 0.0);
  EXPECT_DOUBLE_EQ(missedAll.f1(), 0.0);
  const Counts onlyWrong{0, 3, 0, 0, 0};
  EXPECT_DOUBLE_EQ(onlyWrong.precision(), 0.0);
  EXPECT_DOUBLE_EQ(onlyWrong.recall(), 1.0);
  EXPECT_DOUBLE_EQ(onlyWrong.f1(), 0.0);
}

TEST(LabelSetNames, RoundTrip) {
  for (auto s : {LabelSet::Original, LabelSet::Vis, LabelSet::Twenty})
    EXPECT_EQ(labelSetFromString(toString(s)), s);
  EXPECT_THROW(labelSetFromString("willow-30"), Error);
}

}  // namespace
}  // namespace gts
