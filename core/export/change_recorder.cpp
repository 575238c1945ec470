#include "change_recorder.h"
#include "gts/common/numbers.h"

#include <cmath>

#include "gts/eval/matching.h"

namespace gts::detail {
namespace {

// Smaller differences are rounding, not edits (an unedited pose is the source's to the bit).
constexpr double kPoseEpsilon = 1e-9;
constexpr double kPi = 3.14159265358979323846;

std::string poseChangeText(double metres, double radians) {
  return "moved " + formatFixed(metres * 1e3, 1) + " mm, turned " +
         formatFixed(radians * 180.0 / kPi, 1) + " deg";
}

std::string hypothesisText(const HypothesisKey& h) {
  return "hypothesis " + std::to_string(h.index) + " (score " + formatGeneral(h.score, 3) + ")";
}

}  // namespace

ChangeRecorder::ChangeRecorder(const AnnotationDocument& doc) : doc_(doc) {
  for (const SceneInfo& s : doc.dataset().scenes())
    summary_.scenes.push_back({s.id, s.name, {}});
  // The note is that of the edit that set the field's value as it is now. The log is replayed
  // as one stack of notes per field: an edit or a redo pushes its note, an undo pops the note of
  // the edit it reverted (undo and redo go last-in first-out), so a typed pose whose later drag
  // was undone says "typed", not "dragged".
  for (const ChangeEntry& e : doc.changeLog().entries()) {
    const Change& c = e.change;
    auto& stack = notes_[{c.sceneId, c.viewId, c.objectId, c.index, c.field}];
    if (e.action == "undo") {
      if (!stack.empty()) stack.pop_back();
      continue;
    }
    stack.push_back(e.reason.empty() ? e.command : e.reason);
  }
}

void ChangeRecorder::addChange(ChangeCounts& counts, InstanceChange change, const char* logField) {
  auto it =
      notes_.find({change.sceneId, change.viewId, change.objectId, change.instanceIndex, logField});
  if (it != notes_.end() && !it->second.empty() && !it->second.back().empty())
    change.note = it->second.back();
  else if (change.kind == ChangeKind::Label && change.provenance == Provenance::Auto)
    change.note = "auto label of the recomputed visibility";
  switch (change.kind) {
    case ChangeKind::Pose:
      ++counts.posesEdited;
      break;
    case ChangeKind::Added:
      ++counts.added;
      break;
    case ChangeKind::Promoted:
      ++counts.promoted;
      break;
    case ChangeKind::Removed:
      ++counts.removed;
      break;
    case ChangeKind::Label:
      break;  // counted by the caller, which knows the transition
  }
  summary_.changes.push_back(std::move(change));
}

void ChangeRecorder::recordView(std::size_t sceneIndex, std::size_t viewIndex,
                                const std::vector<ExportedInstance>& exported) {
  ChangeCounts counts;
  for (const ExportedInstance& e : exported) {
    const GtInstance& g = e.instance;
    ++counts.original;
    counts.vis += e.inVis;
    counts.twenty += e.inTwenty;
    InstanceChange c;
    c.sceneId = e.key.sceneId;
    c.viewId = e.key.viewId;
    c.objectId = e.key.objectId;
    c.instanceIndex = e.key.instanceIndex;
    c.provenance = g.provenance;
    c.visibleFraction = g.visibleFraction;
    if (!e.contradiction.empty())
      summary_.contradictions.push_back({e.key.sceneId, e.key.viewId, e.key.objectId,
                                         e.key.instanceIndex, g.label, g.visibleFraction,
                                         e.contradiction});

    const std::optional<GtInstance> source = doc_.sourceInstance(e.key);
    if (!source) {
      const std::optional<InstanceEdit> edit = doc_.edit(e.key);
      const bool promoted = edit && edit->fromHypothesis;
      c.kind = promoted ? ChangeKind::Promoted : ChangeKind::Added;
      c.oldValue = promoted ? hypothesisText(*edit->fromHypothesis) : "absent";
      c.newValue = toString(g.label);
      addChange(counts, c, "instance");
      continue;
    }
    ++counts.sourceInstances;
    c.sourceFraction = source->visibleFraction;
    if (source->label != g.label) {
      ++counts.labelChanges[{source->label, g.label, g.provenance}];
      InstanceChange label = c;
      label.kind = ChangeKind::Label;
      label.oldValue = toString(source->label);
      label.newValue = toString(g.label);
      addChange(counts, label, "label");
    }
    const double moved = (g.pose.translation() - source->pose.translation()).norm();
    const double turned = rotationAngle(source->pose.rotation(), g.pose.rotation());
    if (moved > kPoseEpsilon || turned > kPoseEpsilon) {
      InstanceChange pose = c;
      pose.kind = ChangeKind::Pose;
      pose.newValue = poseChangeText(moved, turned);
      addChange(counts, pose, "pose");
    }
  }
  // Every source instance is either exported or removed; an added one that was removed again
  // never existed as far as the export is concerned.
  for (const auto& [key, edit] : doc_.editsOf(sceneIndex, viewIndex)) {
    if (!edit.removed || edit.added) continue;
    const std::optional<GtInstance> source = doc_.sourceInstance(key);
    if (!source) continue;
    ++counts.sourceInstances;
    InstanceChange c;
    c.sceneId = key.sceneId;
    c.viewId = key.viewId;
    c.objectId = key.objectId;
    c.instanceIndex = key.instanceIndex;
    c.kind = ChangeKind::Removed;
    c.oldValue = toString(source->label);
    c.newValue = "absent";
    c.provenance = Provenance::Manual;
    c.visibleFraction = source->visibleFraction;
    c.sourceFraction = source->visibleFraction;
    addChange(counts, c, "instance");
  }
  summary_.scenes[sceneIndex].counts.add(counts);
  summary_.total.add(counts);
}

}  // namespace gts::detail
