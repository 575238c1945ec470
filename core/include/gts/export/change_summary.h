#pragma once
// What an export changed against its source dataset: per scene and in total, how many labels
// changed and how (from -> to, by provenance), poses edited, instances added, promoted from
// hypotheses and removed, and how many instances each exported label set holds; and one row per
// change of one instance, with the reason from the project's change log when there is one.
// exportCorrected fills it and writes it as changes.md and changes.csv.
#include <map>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include "gts/dataset/types.h"

namespace gts {

enum class ChangeKind { Label, Pose, Added, Promoted, Removed };
const char* toString(ChangeKind k);  // "label", "pose", "added", "promoted", "removed"

// One change of one instance. An instance whose label and pose both changed has two.
struct InstanceChange {
  int sceneId = 0, viewId = 0, objectId = 0, instanceIndex = 0;
  ChangeKind kind = ChangeKind::Label;
  // Label: the label names; Pose: "" and "moved 12.3 mm, turned 4.5 deg"; Added: "absent" and
  // the label; Promoted: "hypothesis 3 (score 0.91)" and the label; Removed: the label and
  // "absent".
  std::string oldValue, newValue;
  Provenance provenance = Provenance::Source;  // of the exported label (Removed: Manual)
  std::optional<double> visibleFraction;       // exported (Removed: the source's)
  std::optional<double> sourceFraction;        // the source's (none for added instances)
  std::string note;  // reason (or command) of the last logged edit of this instance and field
};

struct LabelTransition {
  VisibilityLabel from = VisibilityLabel::Unknown, to = VisibilityLabel::Unknown;
  Provenance provenance = Provenance::Source;  // of the new label
  bool operator<(const LabelTransition& o) const {
    return std::tie(from, to, provenance) < std::tie(o.from, o.to, o.provenance);
  }
};

struct ChangeCounts {
  int sourceInstances = 0;                // in the source dataset
  int original = 0, vis = 0, twenty = 0;  // in willow/ (and bop/), willow-vis/, willow-20/
  std::map<LabelTransition, int> labelChanges;
  int posesEdited = 0, added = 0, promoted = 0, removed = 0;

  int labelsChanged() const;
  int labelsChanged(Provenance provenance) const;  // by the new label's provenance
  void add(const ChangeCounts& other);
};

struct SceneChanges {
  int sceneId = 0;
  std::string name;
  ChangeCounts counts;
};

// A manual label that the recomputed visible fraction contradicts: two answers for one object.
// The label is exported as the user set it; the fraction (and the TUW occlusion file, 1 - it) is
// the measurement.
struct LabelContradiction {
  int sceneId = 0, viewId = 0, objectId = 0, instanceIndex = 0;
  VisibilityLabel label = VisibilityLabel::Unknown;
  std::optional<double> visibleFraction;  // as exported
  std::string reason;
};

struct ChangeSummary {
  std::vector<SceneChanges> scenes;                // in dataset order
  ChangeCounts total;                              // over every scene
  std::vector<InstanceChange> changes;             // view by view in dataset order
  std::vector<LabelContradiction> contradictions;  // view by view in dataset order

  // Markdown: `preamble` lines (what was exported from where), the per-scene table with a total
  // row, the label transitions per scene and in total, and the manual labels that contradict
  // the computed visibility.
  std::string toMarkdown(const std::vector<std::string>& preamble) const;
  // One header line, then one line per change (RFC 4180 quoting):
  // scene,view,object,instance,change,old,new,provenance,visible_fraction,source_fraction,note
  std::string toCsv() const;
};

}  // namespace gts
