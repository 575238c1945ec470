// The change summary as text: Markdown tables for people, CSV rows for tools.
#include <locale>
#include <sstream>

#include "gts/common/numbers.h"
#include "gts/export/change_summary.h"

namespace gts {
namespace {

std::string fractionText(const std::optional<double>& f) {
  return f ? formatFixed(*f, 6) : "";
}

// RFC 4180: a field with a comma, quote or line break is quoted, quotes doubled.
std::string csvField(const std::string& s) {
  if (s.find_first_of(",\"\r\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

// A Markdown table cell: a pipe would end the cell, a line break the row.
std::string mdCell(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '|')
      out += "\\|";
    else if (c == '\n' || c == '\r')
      out += ' ';
    else
      out += c;
  }
  return out;
}

void countsRow(std::ostringstream& md, const std::string& scene, const std::string& name,
               const ChangeCounts& c) {
  md << "| " << mdCell(scene) << " | " << mdCell(name) << " | " << c.sourceInstances << " | "
     << c.original << " | " << c.vis << " | " << c.twenty << " | " << c.labelsChanged() << " ("
     << c.labelsChanged(Provenance::Manual) << " / " << c.labelsChanged(Provenance::Auto) << ") | "
     << c.posesEdited << " | " << c.added << " | " << c.promoted << " | " << c.removed << " |\n";
}

void transitionRows(std::ostringstream& md, const std::string& scene, const ChangeCounts& c) {
  for (const auto& [t, n] : c.labelChanges)
    md << "| " << mdCell(scene) << " | " << toString(t.from) << " → " << toString(t.to) << " | "
       << toString(t.provenance) << " | " << n << " |\n";
}

}  // namespace

const char* toString(ChangeKind k) {
  switch (k) {
    case ChangeKind::Label:
      return "label";
    case ChangeKind::Pose:
      return "pose";
    case ChangeKind::Added:
      return "added";
    case ChangeKind::Promoted:
      return "promoted";
    case ChangeKind::Removed:
      return "removed";
  }
  return "label";
}

int ChangeCounts::labelsChanged() const {
  int n = 0;
  for (const auto& [t, count] : labelChanges)
    n += count;
  return n;
}

int ChangeCounts::labelsChanged(Provenance provenance) const {
  int n = 0;
  for (const auto& [t, count] : labelChanges)
    if (t.provenance == provenance) n += count;
  return n;
}

void ChangeCounts::add(const ChangeCounts& o) {
  sourceInstances += o.sourceInstances;
  original += o.original;
  vis += o.vis;
  twenty += o.twenty;
  for (const auto& [t, n] : o.labelChanges)
    labelChanges[t] += n;
  posesEdited += o.posesEdited;
  added += o.added;
  promoted += o.promoted;
  removed += o.removed;
}

std::string ChangeSummary::toMarkdown(const std::vector<std::string>& preamble) const {
  std::ostringstream md;
  md.imbue(std::locale::classic());  // no digit grouping, whatever the global locale
  md << "# Changes of the exported ground truth\n\n";
  for (const std::string& line : preamble)
    md << line << "  \n";
  md << "\nInstances per label set: Willow (original) " << total.original << ", Willow-Vis "
     << total.vis << ", Willow-20 " << total.twenty << " (source: " << total.sourceInstances
     << ").\n\n## Per scene\n\n"
     << "Labels changed are counted by the new label's provenance (manual / auto); instance counts "
        "are instance-views.\n\n"
     << "| scene | name | source | original | vis | 20 | labels changed (manual / auto) | "
        "poses edited | added | promoted | removed |\n"
     << "|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const SceneChanges& s : scenes)
    countsRow(md, std::to_string(s.sceneId), s.name, s.counts);
  countsRow(md, "**total**", "", total);

  md << "\n## Label changes\n\n";
  if (total.labelChanges.empty()) {
    md << "No label changed.\n";
  } else {
    md << "| scene | change | provenance | instances |\n|---|---|---|---:|\n";
    for (const SceneChanges& s : scenes)
      transitionRows(md, std::to_string(s.sceneId), s.counts);
    transitionRows(md, "**total**", total);
  }
  md << "\nEvery changed instance is listed in changes.csv (" << changes.size() << " rows).\n";

  md << "\n## Manual labels that contradict the computed visibility\n\n";
  if (contradictions.empty()) {
    md << "None: every manual label agrees with the visible fraction computed at export.\n";
  } else {
    md << "The label is exported as set by hand; the visible fraction (and the TUW occlusion "
          "file, which holds 1 - it) is the one computed at export. Check these instances.\n\n"
       << "| scene | view | object | instance | label | visible fraction | why |\n"
       << "|---:|---:|---:|---:|---|---:|---|\n";
    for (const LabelContradiction& c : contradictions)
      md << "| " << c.sceneId << " | " << c.viewId << " | " << c.objectId << " | "
         << c.instanceIndex << " | " << toString(c.label) << " | "
         << fractionText(c.visibleFraction) << " | " << mdCell(c.reason) << " |\n";
  }
  return md.str();
}

std::string ChangeSummary::toCsv() const {
  std::ostringstream csv;
  csv.imbue(std::locale::classic());  // no digit grouping, whatever the global locale
  csv << "scene,view,object,instance,change,old,new,provenance,visible_fraction,source_fraction,"
         "note\n";
  for (const InstanceChange& c : changes)
    csv << c.sceneId << ',' << c.viewId << ',' << c.objectId << ',' << c.instanceIndex << ','
        << toString(c.kind) << ',' << csvField(c.oldValue) << ',' << csvField(c.newValue) << ','
        << toString(c.provenance) << ',' << fractionText(c.visibleFraction) << ','
        << fractionText(c.sourceFraction) << ',' << csvField(c.note) << '\n';
  return csv.str();
}

}  // namespace gts
