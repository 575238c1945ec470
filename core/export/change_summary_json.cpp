#include "change_summary_json.h"

#include "gts/common/error.h"

using nlohmann::json;

namespace gts::detail {

namespace {

json optional(const std::optional<double>& v) {
  return v ? json(*v) : json(nullptr);
}

std::optional<double> optionalFrom(const json& v) {
  if (v.is_null()) return std::nullopt;
  return v.get<double>();
}

ChangeKind kindFrom(const std::string& s) {
  for (ChangeKind k : {ChangeKind::Label, ChangeKind::Pose, ChangeKind::Added, ChangeKind::Promoted,
                       ChangeKind::Removed})
    if (s == toString(k)) return k;
  throw Error("unknown change kind \"" + s + "\"");
}

json countsJson(const ChangeCounts& c) {
  json transitions = json::array();
  for (const auto& [t, n] : c.labelChanges)
    transitions.push_back({toString(t.from), toString(t.to), toString(t.provenance), n});
  return {{"source_instances", c.sourceInstances},
          {"original", c.original},
          {"vis", c.vis},
          {"twenty", c.twenty},
          {"label_changes", transitions},
          {"poses_edited", c.posesEdited},
          {"added", c.added},
          {"promoted", c.promoted},
          {"removed", c.removed}};
}

ChangeCounts countsFrom(const json& j) {
  ChangeCounts c;
  c.sourceInstances = j.at("source_instances").get<int>();
  c.original = j.at("original").get<int>();
  c.vis = j.at("vis").get<int>();
  c.twenty = j.at("twenty").get<int>();
  for (const json& t : j.at("label_changes"))
    c.labelChanges[{visibilityLabelFromString(t.at(0).get<std::string>()),
                    visibilityLabelFromString(t.at(1).get<std::string>()),
                    provenanceFromString(t.at(2).get<std::string>())}] = t.at(3).get<int>();
  c.posesEdited = j.at("poses_edited").get<int>();
  c.added = j.at("added").get<int>();
  c.promoted = j.at("promoted").get<int>();
  c.removed = j.at("removed").get<int>();
  return c;
}

}  // namespace

json changeSummaryJson(const ChangeSummary& s) {
  json scenes = json::array(), changes = json::array(), contradictions = json::array();
  for (const SceneChanges& c : s.scenes)
    scenes.push_back({{"id", c.sceneId}, {"name", c.name}, {"counts", countsJson(c.counts)}});
  for (const InstanceChange& c : s.changes)
    changes.push_back({{"scene", c.sceneId},
                       {"view", c.viewId},
                       {"object", c.objectId},
                       {"k", c.instanceIndex},
                       {"kind", toString(c.kind)},
                       {"old", c.oldValue},
                       {"new", c.newValue},
                       {"provenance", toString(c.provenance)},
                       {"visible_fraction", optional(c.visibleFraction)},
                       {"source_fraction", optional(c.sourceFraction)},
                       {"note", c.note}});
  for (const LabelContradiction& c : s.contradictions)
    contradictions.push_back({{"scene", c.sceneId},
                              {"view", c.viewId},
                              {"object", c.objectId},
                              {"k", c.instanceIndex},
                              {"label", toString(c.label)},
                              {"visible_fraction", optional(c.visibleFraction)},
                              {"reason", c.reason}});
  return {{"scenes", scenes},
          {"total", countsJson(s.total)},
          {"changes", changes},
          {"contradictions", contradictions}};
}

ChangeSummary changeSummaryFromJson(const json& j) {
  ChangeSummary s;
  for (const json& c : j.at("scenes"))
    s.scenes.push_back(
        {c.at("id").get<int>(), c.at("name").get<std::string>(), countsFrom(c.at("counts"))});
  s.total = countsFrom(j.at("total"));
  for (const json& c : j.at("changes")) {
    InstanceChange i;
    i.sceneId = c.at("scene").get<int>();
    i.viewId = c.at("view").get<int>();
    i.objectId = c.at("object").get<int>();
    i.instanceIndex = c.at("k").get<int>();
    i.kind = kindFrom(c.at("kind").get<std::string>());
    i.oldValue = c.at("old").get<std::string>();
    i.newValue = c.at("new").get<std::string>();
    i.provenance = provenanceFromString(c.at("provenance").get<std::string>());
    i.visibleFraction = optionalFrom(c.at("visible_fraction"));
    i.sourceFraction = optionalFrom(c.at("source_fraction"));
    i.note = c.at("note").get<std::string>();
    s.changes.push_back(std::move(i));
  }
  for (const json& c : j.at("contradictions"))
    s.contradictions.push_back(
        {c.at("scene").get<int>(), c.at("view").get<int>(), c.at("object").get<int>(),
         c.at("k").get<int>(), visibilityLabelFromString(c.at("label").get<std::string>()),
         optionalFrom(c.at("visible_fraction")), c.at("reason").get<std::string>()});
  return s;
}

}  // namespace gts::detail
