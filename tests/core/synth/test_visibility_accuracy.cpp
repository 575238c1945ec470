// Automatic visibility scored against the generator's exact visible fractions on the small
// preset: the accuracy targets, met by the default (occluder-aware) rule, which also
// beats BOP's rule (the reason it is the default).
#include <gtest/gtest.h>

#include "gts/io/open_dataset.h"
#include "gts/synth/synthesize.h"
#include "gts/visibility/accuracy.h"
#include "test_support.h"

namespace gts {
namespace {

TEST(VisibilityAccuracy, SmallSyntheticDatasetMeetsTheTargets) {
  NullProgress progress;
  const auto dir = test::freshDir("visibility_accuracy");
  const SynthSummary made = synthesizeDataset(SynthOptions::small(), dir, progress);
  const auto dataset = openDataset(dir);
  const DatasetVisibility r = computeDatasetVisibility(*dataset, {}, progress);
  ASSERT_EQ(static_cast<int>(r.views.size()), made.views);
  EXPECT_EQ(r.instanceCount(), made.instances) << "every synthetic object has a mesh";
  EXPECT_TRUE(r.notes.empty());

  const AccuracyReport a = scoreAccuracy(r);
  ASSERT_EQ(a.instances, made.instances);
  EXPECT_EQ(a.rule, VisibilityRule::OccluderAware);
  EXPECT_LE(a.occluderAware.meanAbsError, 0.02);
  EXPECT_GE(a.occluderAware.fullyOccluded.accuracy(), 0.99);
  EXPECT_GE(a.occluderAware.willow20.accuracy(), 0.98);
  EXPECT_TRUE(a.maeMet() && a.fullyOccludedMet() && a.willow20Met() && a.reviewRecallMet());
  // With the Kinect sensor model's clustered holes and projector shadows, flagging every label
  // error costs more than the 5 % target (about 12 % on the default set; README): a bound that
  // catches a flag rule gone loose, not the target.
  EXPECT_LE(a.review.share(), 0.15);
  // The generator's fully occluded instances are all found.
  EXPECT_EQ(a.occluderAware.fullyOccluded.truePositive, made.fullyOccluded);
  // BOP's rule counts every pixel without depth visible: further off than the default.
  EXPECT_LT(a.occluderAware.meanAbsError, a.bop.meanAbsError);

  int review = 0, fully = 0;
  for (const ViewResult& v : r.views)
    for (const InstanceResult& i : v.instances) {
      EXPECT_EQ(i.fractionAtDelta.size(), 4u);
      review += i.needsReview;
      fully += i.autoLabel == VisibilityLabel::FullyOccluded;
      EXPECT_EQ(i.needsReview, !i.reviewReason.empty());
    }
  EXPECT_EQ(fully, made.fullyOccluded);
  EXPECT_GT(review, 0) << "some instances of a cluttered scene sit near a threshold";
  EXPECT_LT(review, made.instances / 2);
}

}  // namespace
}  // namespace gts
