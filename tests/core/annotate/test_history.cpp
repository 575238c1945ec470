// The undo history and the change log it writes.
#include <gtest/gtest.h>

#include <algorithm>

#include "gts/annotate/history.h"
#include "gts/common/error.h"
#include "memory_dataset.h"

namespace gts {
namespace {

const InstanceKey kA{2, 0, 1, 0}, kB{1, 10, 2, 0};

std::unique_ptr<Command> label(const InstanceKey& k, VisibilityLabel l, std::string why = {}) {
  return std::make_unique<SetLabelCommand>(k, l, Provenance::Manual, std::nullopt, std::move(why));
}

// 2024-05-01T12:00:00Z plus one second per call.
History::Clock steppingClock() {
  auto t = std::make_shared<std::chrono::system_clock::time_point>(
      std::chrono::system_clock::from_time_t(1714564800));
  return [t] { return *t += std::chrono::seconds(1); };
}

TEST(History, UndoAndRedoWalkTheStack) {
  AnnotationDocument doc(test::makeMemoryDataset());
  History h(doc);
  EXPECT_FALSE(h.canUndo());
  EXPECT_FALSE(h.canRedo());
  EXPECT_EQ(h.undoText(), "");
  h.execute(label(kA, VisibilityLabel::Partial));
  h.execute(label(kA, VisibilityLabel::FullyOccluded));
  h.execute(std::make_unique<RemoveInstanceCommand>(kB));
  EXPECT_EQ(h.count(), 3u);
  EXPECT_EQ(h.undoText(), "Remove object 2 #0");
  EXPECT_FALSE(doc.contains(kB));

  h.undo();
  EXPECT_TRUE(doc.contains(kB));
  EXPECT_EQ(h.redoText(), "Remove object 2 #0");
  h.undo();
  EXPECT_EQ(doc.instance(kA)->label, VisibilityLabel::Partial);
  h.undo();
  EXPECT_EQ(doc.instance(kA)->label, VisibilityLabel::Visible);
  EXPECT_FALSE(doc.isEdited(kA));
  EXPECT_FALSE(h.canUndo());
  h.undo();  // nothing left: a no-op
  EXPECT_EQ(h.index(), 0u);

  h.redo();
  h.redo();
  EXPECT_EQ(doc.instance(kA)->label, VisibilityLabel::FullyOccluded);
  EXPECT_EQ(h.index(), 2u);
  EXPECT_TRUE(h.canRedo());
  h.redo();
  EXPECT_FALSE(doc.contains(kB));
  EXPECT_FALSE(h.canRedo());
}

TEST(History, ANewCommandClearsTheRedoTail) {
  AnnotationDocument doc(test::makeMemoryDataset());
  History h(doc);
  h.execute(label(kA, VisibilityLabel::Partial));
  h.execute(label(kA, VisibilityLabel::FullyOccluded));
  h.undo();
  ASSERT_TRUE(h.canRedo());
  h.execute(label(kB, VisibilityLabel::Ignore));
  EXPECT_FALSE(h.canRedo());
  EXPECT_EQ(h.count(), 2u);
  EXPECT_EQ(doc.instance(kA)->label, VisibilityLabel::Partial);
  h.undo();
  h.undo();
  EXPECT_FALSE(doc.isEdited(kA));
  EXPECT_FALSE(doc.isEdited(kB));
}

TEST(History, FailedAndEmptyCommandsAreNotRecorded) {
  AnnotationDocument doc(test::makeMemoryDataset());
  History h(doc);
  EXPECT_THROW(h.execute(std::make_unique<RemoveInstanceCommand>(InstanceKey{2, 0, 9, 0})), Error);
  EXPECT_FALSE(h.execute(std::make_unique<BatchCommand>("nothing")));
  EXPECT_EQ(h.count(), 0u);
  EXPECT_TRUE(doc.changeLog().empty());
  EXPECT_TRUE(h.isClean());
}

TEST(History, CleanStateFollowsSavesLikeQUndoStack) {
  AnnotationDocument doc(test::makeMemoryDataset());
  History h(doc);
  int cleanChanges = 0;
  std::vector<History::Event> events;
  const int id = h.addObserver([&](History::Event e, const Command*) {
    events.push_back(e);
    if (e == History::Event::CleanChanged) ++cleanChanges;
  });
  EXPECT_FALSE(h.isModified());
  h.execute(label(kA, VisibilityLabel::Partial));
  EXPECT_TRUE(h.isModified());
  h.setClean();
  EXPECT_EQ(h.cleanIndex(), 1);
  h.execute(label(kA, VisibilityLabel::Ignore));
  EXPECT_TRUE(h.isModified());
  h.undo();
  EXPECT_TRUE(h.isClean()) << "back at the saved state";
  h.undo();
  EXPECT_TRUE(h.isModified());
  h.execute(label(kB, VisibilityLabel::Ignore));  // drops the saved state from the stack
  EXPECT_EQ(h.cleanIndex(), -1);
  h.undo();
  EXPECT_TRUE(h.isModified()) << "the saved state cannot be reached any more";
  EXPECT_EQ(cleanChanges, 5);
  EXPECT_EQ(events.front(), History::Event::Executed);
  h.removeObserver(id);
  h.clear();
  EXPECT_EQ(h.count(), 0u);
  EXPECT_TRUE(h.isClean());
  EXPECT_EQ(cleanChanges, 5) << "removed observers are not called";
}

TEST(History, ChangeLogRecordsDoUndoAndRedo) {
  AnnotationDocument doc(test::makeMemoryDataset());
  History h(doc);
  h.setClock(steppingClock());
  h.execute(label(kA, VisibilityLabel::Partial, "half behind the box, \"really\""));
  h.undo();
  h.redo();
  const auto& log = doc.changeLog().entries();
  ASSERT_EQ(log.size(), 3u);
  EXPECT_EQ(log[0].time, "2024-05-01T12:00:01Z");
  EXPECT_EQ(log[2].time, "2024-05-01T12:00:03Z");
  EXPECT_EQ(log[0].action, "do");
  EXPECT_EQ(log[1].action, "undo");
  EXPECT_EQ(log[2].action, "redo");
  EXPECT_EQ(log[0].change.field, "label");
  EXPECT_EQ(log[0].change.sceneId, 2);
  EXPECT_EQ(log[0].change.objectId, 1);
  EXPECT_EQ(log[0].change.oldValue, "visible (source, 0.9)");
  EXPECT_EQ(log[0].change.newValue, "partial (manual, 0.9)");
  EXPECT_EQ(log[1].change.oldValue, log[0].change.newValue) << "an undo goes back";
  EXPECT_EQ(log[1].change.newValue, log[0].change.oldValue);
  EXPECT_EQ(log[0].reason, "half behind the box, \"really\"");
  EXPECT_EQ(log[0].command, "Set object 1 #0 to partial");

  const std::string csv = doc.changeLog().toCsv();
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "time,action,step,scene,view,object,index,field,old,new,reason,command");
  EXPECT_NE(csv.find("2024-05-01T12:00:01Z,do,1,2,0,1,0,label,\"visible (source, 0.9)\","
                     "\"partial (manual, 0.9)\",\"half behind the box, \"\"really\"\"\","
                     "Set object 1 #0 to partial\n"),
            std::string::npos)
      << csv;
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 4);
}

TEST(History, BatchIsOneUndoStepAndLogsEveryChange) {
  AnnotationDocument doc(test::makeMemoryDataset());
  History h(doc);
  auto batch = std::make_unique<BatchCommand>("Set 2 labels", "review pass");
  batch->add(label(kA, VisibilityLabel::Ignore));
  batch->add(label(kB, VisibilityLabel::Ignore));
  h.execute(std::move(batch));
  EXPECT_EQ(h.count(), 1u);
  EXPECT_EQ(doc.changeLog().size(), 2u);
  EXPECT_EQ(doc.changeLog().entries()[1].reason, "review pass");
  // One action of two entries: the log says what changed where, and counts what the user did.
  EXPECT_EQ(doc.changeLog().entries()[0].step, doc.changeLog().entries()[1].step);
  EXPECT_EQ(doc.changeLog().actionCount(), 1u);
  h.undo();
  EXPECT_FALSE(doc.isEdited(kA));
  EXPECT_FALSE(doc.isEdited(kB));
  EXPECT_EQ(doc.changeLog().size(), 4u);
  EXPECT_EQ(doc.changeLog().actionCount(), 2u);
  EXPECT_GT(doc.changeLog().entries()[2].step, doc.changeLog().entries()[1].step);
}

TEST(ChangeLog, EntriesOfOlderLogsWithoutStepsCountByTheirAction) {
  // A project written before steps were kept: the entries of one action share time, action and
  // command.
  ChangeLog log;
  const auto entry = [](const char* time, const char* action, const char* command, int view) {
    ChangeEntry e;
    e.time = time;
    e.action = action;
    e.command = command;
    e.change.viewId = view;
    e.change.field = "pose";
    return e;
  };
  for (int v = 0; v < 4; ++v)
    log.append(entry("2024-05-01T12:00:01Z", "do", "Set pose", v));
  for (int v = 0; v < 4; ++v)
    log.append(entry("2024-05-01T12:00:01Z", "undo", "Set pose", v));
  log.append(entry("2024-05-01T12:00:09Z", "do", "Set label", 0));
  EXPECT_EQ(log.size(), 9u);
  EXPECT_EQ(log.actionCount(), 3u);
  EXPECT_EQ(log.nextStep(), 1);
}

TEST(ChangeLog, IsoUtcFormatsWholeSeconds) {
  EXPECT_EQ(isoUtc(std::chrono::system_clock::from_time_t(0)), "1970-01-01T00:00:00Z");
  EXPECT_EQ(
      isoUtc(std::chrono::system_clock::from_time_t(1714564800) + std::chrono::milliseconds(999)),
      "2024-05-01T12:00:00Z");
}

}  // namespace
}  // namespace gts

namespace gts {
namespace {

TEST(History, AMergedCommandIsOneStepWithOneLogEntryPerChange) {
  AnnotationDocument doc(test::makeMemoryDataset());
  History h(doc);
  const InstanceKey key{2, 0, 1, 0};  // scene 2 has no camera poses: one view per edit
  const Eigen::Isometry3d start = doc.instance(key)->pose;
  Eigen::Isometry3d p = start;
  h.execute(std::make_unique<SetPoseCommand>(key, p, "nudge"));
  h.setClean();
  for (int i = 0; i < 5; ++i) {
    p.translation().x() += 0.001;
    EXPECT_TRUE(h.executeMerged(std::make_unique<SetPoseCommand>(key, p, "nudge")));
  }
  EXPECT_EQ(h.count(), 1u);
  EXPECT_EQ(doc.instance(key)->pose.translation().x(), p.translation().x());
  EXPECT_EQ(doc.changeLog().size(), 1u) << "the run is one change in the log";
  EXPECT_FALSE(h.isClean()) << "the state saved after the first step is gone";
  EXPECT_EQ(h.cleanIndex(), -1);
  h.undo();
  EXPECT_TRUE(doc.instance(key)->pose.isApprox(start, 0)) << "one undo: back before the run";
  // With something to redo there is nothing to join: a plain execute.
  EXPECT_TRUE(h.executeMerged(std::make_unique<SetPoseCommand>(key, p, "nudge")));
  EXPECT_EQ(h.count(), 1u);
  EXPECT_EQ(h.index(), 1u);
}

}  // namespace
}  // namespace gts
