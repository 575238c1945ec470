// Edit commands: each one changes what it says and reverts exactly; auto labels leave a user's
// labels alone; a failing batch leaves nothing behind.
#include <gtest/gtest.h>

#include "gts/annotate/commands.h"
#include "gts/annotate/document.h"
#include "gts/common/error.h"
#include "memory_dataset.h"

namespace gts {
namespace {

using test::expectSameInstances;
using test::poseDistance;

// Scene 2 view 0 (indices 1, 0) has object 1 #0 and no camera pose: single-view edits.
const InstanceKey kSingle{2, 0, 1, 0};
// Scene 1 view 10 (indices 0, 0), object 2 #0: the instance with stats.
const InstanceKey kWithStats{1, 10, 2, 0};

struct Snapshot {
  std::vector<std::vector<GtInstance>> views;
  std::vector<std::vector<InstanceKey>> keys;
  Corrections corrections;
};

Snapshot snapshot(const AnnotationDocument& doc) {
  Snapshot s;
  for (std::size_t sc = 0; sc < doc.dataset().scenes().size(); ++sc)
    for (std::size_t v = 0; v < doc.dataset().scenes()[sc].views.size(); ++v) {
      s.views.push_back(doc.instances(sc, v));
      s.keys.push_back(doc.keys(sc, v));
    }
  s.corrections = doc.corrections();
  return s;
}

void expectSameState(const Snapshot& a, const Snapshot& b) {
  ASSERT_EQ(a.views.size(), b.views.size());
  for (std::size_t i = 0; i < a.views.size(); ++i) {
    expectSameInstances(a.views[i], b.views[i], "view " + std::to_string(i));
    EXPECT_EQ(a.keys[i], b.keys[i]);
  }
  EXPECT_EQ(a.corrections.instances.size(), b.corrections.instances.size());
  EXPECT_EQ(a.corrections.rejected, b.corrections.rejected);
}

// Applies and reverts `cmd`, checking that revert restores everything, and that applying again
// (redo) gives the same state as the first apply.
Snapshot applyRevertApply(AnnotationDocument& doc, Command& cmd) {
  const Snapshot before = snapshot(doc);
  cmd.apply(doc);
  const Snapshot after = snapshot(doc);
  cmd.revert(doc);
  expectSameState(snapshot(doc), before);
  cmd.apply(doc);
  expectSameState(snapshot(doc), after);
  return after;
}

TEST(Commands, SetLabelAppliesAndRevertsExactly) {
  AnnotationDocument doc(test::makeMemoryDataset());
  SetLabelCommand cmd(kSingle, VisibilityLabel::FullyOccluded, Provenance::Manual, 0.0, "behind");
  applyRevertApply(doc, cmd);
  const GtInstance g = *doc.instance(kSingle);
  EXPECT_EQ(g.label, VisibilityLabel::FullyOccluded);
  EXPECT_EQ(g.provenance, Provenance::Manual);
  EXPECT_EQ(g.visibleFraction, 0.0);
  EXPECT_TRUE(doc.isEdited(kSingle));
  ASSERT_EQ(cmd.changes().size(), 1u);
  EXPECT_EQ(cmd.changes()[0].field, "label");
  EXPECT_EQ(cmd.changes()[0].oldValue, "visible (source, 0.9)");
  EXPECT_EQ(cmd.changes()[0].newValue, "fully_occluded (manual, 0)");
  cmd.revert(doc);
  EXPECT_FALSE(doc.isEdited(kSingle)) << "a revert must leave no correction behind";
  EXPECT_THROW(SetLabelCommand({2, 0, 7, 0}, VisibilityLabel::Visible).apply(doc), Error);
}

TEST(Commands, SetPoseAppliesAndRevertsToTheBit) {
  AnnotationDocument doc(test::makeMemoryDataset());
  const GtInstance source = *doc.instance(kWithStats);
  ASSERT_TRUE(source.stats);
  const Eigen::Isometry3d moved = test::rigid(0.01, 0.02, -0.03, 0.001, -0.002, 0.7);
  SetPoseCommand cmd(kWithStats, moved, "", PoseScope::View);
  applyRevertApply(doc, cmd);
  EXPECT_LE(poseDistance(doc.instance(kWithStats)->pose, moved), 1e-12);
  EXPECT_FALSE(doc.instance(kWithStats)->stats) << "stats of the old pose must not survive";
  EXPECT_EQ(doc.instance(kWithStats)->label, source.label);
  cmd.revert(doc);
  EXPECT_EQ(doc.instance(kWithStats)->pose.matrix(), source.pose.matrix());
  EXPECT_TRUE(doc.instance(kWithStats)->stats);
}

TEST(Commands, AddInstanceTakesTheNextFreeIndexAndReverts) {
  AnnotationDocument doc(test::makeMemoryDataset());
  EXPECT_EQ(doc.nextInstanceIndex(1, 10, 2), 2);
  EXPECT_EQ(doc.nextInstanceIndex(1, 10, 5), 0);
  GtInstance g;
  g.objectId = 2;
  g.pose = test::rigid(0, 0, 0, 0.1, 0.1, 1.0);
  g.label = VisibilityLabel::Partial;
  AddInstanceCommand cmd(1, 10, g, "missed");
  applyRevertApply(doc, cmd);
  EXPECT_EQ(cmd.key(), (InstanceKey{1, 10, 2, 2}));
  EXPECT_TRUE(doc.isAdded(cmd.key()));
  const auto keys = doc.keys(0, 0);
  ASSERT_EQ(keys.size(), 4u);
  EXPECT_EQ(keys.back(), cmd.key()) << "added instances come after the source's";
  EXPECT_EQ(doc.instance(cmd.key())->provenance, Provenance::Manual);
  EXPECT_EQ(doc.instances(0, 0).back().instanceIndex, 2);
  EXPECT_THROW(AddInstanceCommand(1, 99, g).apply(doc), Error);
}

TEST(Commands, RemoveInstanceAppliesAndReverts) {
  AnnotationDocument doc(test::makeMemoryDataset());
  RemoveInstanceCommand cmd(kWithStats, "wrong object");
  applyRevertApply(doc, cmd);
  EXPECT_FALSE(doc.contains(kWithStats));
  EXPECT_TRUE(doc.isRemoved(kWithStats));
  EXPECT_EQ(doc.instances(0, 0).size(), 2u);
  EXPECT_THROW(RemoveInstanceCommand(kWithStats).apply(doc), Error) << "removed already";

  // A removed added instance keeps its key, so the next one added gets another.
  GtInstance g;
  g.objectId = 1;
  AddInstanceCommand add(2, 0, g);
  add.apply(doc);
  RemoveInstanceCommand(add.key()).apply(doc);
  AddInstanceCommand again(2, 0, g);
  again.apply(doc);
  EXPECT_NE(again.key(), add.key());
}

TEST(Commands, CountLabelChangesLeavesOutConfirmedAndManualLabels) {
  AnnotationDocument doc(test::makeMemoryDataset());
  const InstanceKey a{1, 10, 1, 0}, b{1, 10, 2, 0};
  const VisibilityLabel la = doc.instance(a)->label;
  const VisibilityLabel other =
      la == VisibilityLabel::Partial ? VisibilityLabel::Visible : VisibilityLabel::Partial;
  // a: the computation confirms its label (a provenance change only); b: a new label.
  std::vector<AutoLabel> labels{{a, la, 0.5}, {b, other, 0.4}};
  if (doc.instance(b)->label == other) labels[1].label = VisibilityLabel::FullyOccluded;
  EXPECT_EQ(countLabelChanges(doc, labels), 1u);
  EXPECT_EQ(makeAutoLabelCommand(doc, labels)->size(), 2u);
  // A manual label is never changed, so never counted.
  SetLabelCommand manual(b, VisibilityLabel::Ignore);
  manual.apply(doc);
  EXPECT_EQ(countLabelChanges(doc, labels), 0u);
}

TEST(Commands, PromoteHypothesisAddsAVisibleManualInstance) {
  AnnotationDocument doc(test::makeMemoryDataset());
  Hypothesis h;
  h.sceneId = 2;
  h.viewId = 1;
  h.objectId = 2;
  h.score = 0.83;
  h.pose = test::rigid(0.3, 0.2, 0.1, 0.0, 0.05, 0.9);
  const HypothesisKey hk = hypothesisKey(h, 4);
  RejectHypothesisCommand(hk).apply(doc);  // promoting lifts an earlier rejection
  PromoteHypothesisCommand cmd(h, 4, "detector was right");
  applyRevertApply(doc, cmd);
  EXPECT_TRUE(doc.isPromoted(hk));
  EXPECT_FALSE(doc.isRejected(hk));
  const GtInstance g = *doc.instance(cmd.key());
  EXPECT_EQ(g.objectId, 2);
  EXPECT_EQ(g.instanceIndex, 0);
  EXPECT_EQ(g.label, VisibilityLabel::Visible);
  EXPECT_EQ(g.provenance, Provenance::Manual);
  EXPECT_LE(poseDistance(g.pose, h.pose), 1e-12);
  EXPECT_EQ(doc.edit(cmd.key())->fromHypothesis, hk);
  EXPECT_THROW(PromoteHypothesisCommand(h, 4).apply(doc), Error) << "promoted twice";
  cmd.revert(doc);
  EXPECT_TRUE(doc.isRejected(hk)) << "revert restores the rejection";
  EXPECT_FALSE(doc.isPromoted(hk));
}

TEST(Commands, RejectHypothesisAppliesAndReverts) {
  AnnotationDocument doc(test::makeMemoryDataset());
  const HypothesisKey hk{1, 11, 0, 2, 0.25};
  RejectHypothesisCommand cmd(hk);
  applyRevertApply(doc, cmd);
  EXPECT_TRUE(doc.isRejected(hk));
  EXPECT_FALSE(doc.isRejected(HypothesisKey{1, 11, 0, 2, 0.26})) << "the score is in the key";
  EXPECT_EQ(doc.rejectedHypotheses().size(), 1u);
  EXPECT_THROW(RejectHypothesisCommand(hk).apply(doc), Error);
  EXPECT_THROW(RejectHypothesisCommand({9, 9, 0, 1, 0.5}).apply(doc), Error) << "no such view";
}

TEST(Commands, AutoLabelsNeverOverwriteManualOnes) {
  AnnotationDocument doc(test::makeMemoryDataset());
  const InstanceKey manual{1, 10, 1, 0}, other{1, 10, 2, 1};
  SetLabelCommand(manual, VisibilityLabel::Ignore).apply(doc);
  const std::vector<AutoLabel> labels{{manual, VisibilityLabel::FullyOccluded, 0.0},
                                      {kWithStats, VisibilityLabel::Partial, 0.35},
                                      {other, VisibilityLabel::FullyOccluded, 0.0},
                                      {{1, 10, 9, 0}, VisibilityLabel::Visible, 1.0}};
  auto batch = makeAutoLabelCommand(doc, labels, "recomputed");
  EXPECT_EQ(batch->size(), 2u) << "the manual and the unknown instance are skipped";
  applyRevertApply(doc, *batch);
  EXPECT_EQ(doc.instance(manual)->label, VisibilityLabel::Ignore);
  EXPECT_EQ(doc.instance(manual)->provenance, Provenance::Manual);
  EXPECT_EQ(doc.instance(kWithStats)->provenance, Provenance::Auto);
  EXPECT_EQ(doc.instance(kWithStats)->visibleFraction, 0.35);
  EXPECT_EQ(doc.instance(other)->label, VisibilityLabel::FullyOccluded);
  EXPECT_EQ(batch->changes().size(), 2u);
  // The same labels again change nothing.
  EXPECT_TRUE(makeAutoLabelCommand(doc, labels)->empty());
  // An auto label is replaced by the next recompute.
  auto next = makeAutoLabelCommand(doc, {{other, VisibilityLabel::Partial, 0.3}});
  ASSERT_EQ(next->size(), 1u);
  next->apply(doc);
  EXPECT_EQ(doc.instance(other)->label, VisibilityLabel::Partial);
}

TEST(Commands, AFailingBatchLeavesTheDocumentAsItWas) {
  AnnotationDocument doc(test::makeMemoryDataset());
  const Snapshot before = snapshot(doc);
  BatchCommand batch("Remove two");
  batch.add(std::make_unique<RemoveInstanceCommand>(kSingle));
  batch.add(std::make_unique<SetLabelCommand>(kWithStats, VisibilityLabel::Ignore));
  batch.add(std::make_unique<RemoveInstanceCommand>(InstanceKey{2, 0, 42, 0}));  // no such
  EXPECT_THROW(batch.apply(doc), Error);
  expectSameState(snapshot(doc), before);
  EXPECT_TRUE(doc.corrections().instances.empty());
}

TEST(Document, EffectiveInstancesApplyEveryKindOfCorrection) {
  test::MemoryBackend* backend = nullptr;
  AnnotationDocument doc(test::makeMemoryDataset(&backend));
  const auto source = doc.dataset().instances(0, 0);
  expectSameInstances(doc.instances(0, 0), source, "unedited");
  const int loads = backend->instanceLoads;
  doc.instances(0, 0);
  doc.keys(0, 0);
  EXPECT_EQ(backend->instanceLoads, loads) << "a view's source is read once";

  SetLabelCommand(kWithStats, VisibilityLabel::Ignore).apply(doc);
  RemoveInstanceCommand({1, 10, 1, 0}).apply(doc);
  const auto edited = doc.instances(0, 0);
  ASSERT_EQ(edited.size(), 2u);
  EXPECT_EQ(edited[0].objectId, 2);
  EXPECT_EQ(edited[0].label, VisibilityLabel::Ignore);
  EXPECT_TRUE(edited[0].stats) << "a label edit keeps the stats";
  const auto edits = doc.editsOf(0, 0);
  EXPECT_EQ(edits.size(), 2u);
  EXPECT_TRUE(edits.at({1, 10, 1, 0}).removed);
  EXPECT_TRUE(doc.editsOf(0, 1).empty());
  EXPECT_THROW(doc.editsOf(0, 5), Error);
  EXPECT_THROW(doc.instances(4, 0), Error);
  EXPECT_EQ(doc.indexOf(2, 1), std::make_pair(std::size_t{1}, std::size_t{1}));
  EXPECT_FALSE(doc.indexOf(2, 7));
}

}  // namespace
}  // namespace gts
