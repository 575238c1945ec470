// merge visibility: the JSON reports of `visibility --shard K/N --report PART.json` joined into
// the report one run over every scene writes (CSV or JSON). The rows are taken as the shards
// wrote them, scene by scene in the run's order; the totals are summed and the accuracy is scored
// again over the joined rows, in the same order as a single run, so its sums come out the same.
// Only the wall time differs: the merged "seconds" is the sum of the shards'.
#include "visibility_merge.h"

#include <fstream>
#include <nlohmann/json.hpp>

#include "gts/common/error.h"
#include "gts/io/atomic_file.h"
#include "gts/visibility/sensitivity.h"
#include "visibility_report.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace gts::cli {

namespace {

struct ShardReport {
  ShardRecord record;
  json doc;
};

ShardReport readShardReport(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw Error(file, "cannot be read");
  ShardReport r;
  try {
    r.doc = json::parse(in);
    if (!r.doc.is_object() || !r.doc.contains("instances"))
      throw Error(file, "is not a visibility report (visibility --report FILE.json writes one)");
    if (!r.doc.contains("shard"))
      throw Error(file, "is not a shard's report (visibility --shard K/N --report writes one)");
    const json& sh = r.doc.at("shard");
    r.record.file = file;
    r.record.shard = {sh.at("index").get<int>(), sh.at("count").get<int>()};
    if (r.record.shard.count < 1 || r.record.shard.index < 1 ||
        r.record.shard.index > r.record.shard.count)
      throw Error(file, "names an impossible shard " + toString(r.record.shard));
    r.record.shardScenes = sh.at("scenes").get<std::vector<int>>();
    r.record.runScenes = sh.at("run_scenes").get<std::vector<int>>();
    for (const char* key : {"dataset", "rule", "delta_mm", "sensitivity_deltas_mm", "fill_radius",
                            "grazing_deg", "policy"})
      r.record.sameInEveryShard.emplace_back(std::string("settings (") + key + ")",
                                             r.doc.at(key).dump());
  } catch (const json::exception& e) {
    throw Error(file, std::string("is not a valid visibility report: ") + e.what());
  }
  return r;
}

LabelPolicy policyOf(const json& p) {
  LabelPolicy policy;
  policy.fullyOccludedBelow = p.at("fully_occluded_below").get<double>();
  policy.partialBelow = p.at("partial_below").get<double>();
  policy.twentyThreshold = p.at("willow20_threshold").get<double>();
  policy.reviewMargin = p.at("review_margin").get<double>();
  if (p.contains("ignore_band"))
    policy.ignore = LabelPolicy::Band{p["ignore_band"].at(0).get<double>(),
                                      p["ignore_band"].at(1).get<double>()};
  return policy;
}

InstanceResult instanceOf(const json& row) {
  InstanceResult i;
  i.objectId = row.at("object").get<int>();
  i.instanceIndex = row.at("k").get<int>();
  i.computed = row.at("computed").get<bool>();
  if (!row.at("source_fraction").is_null()) i.sourceFraction = row["source_fraction"].get<double>();
  if (!i.computed) return i;
  i.bop.visibFract = row.at("bop_fraction").get<double>();
  i.bop.pxCountAll = row.at("px_count_all").get<int>();
  i.bop.pxCountValid = row.at("px_count_valid").get<int>();
  i.bop.pxCountVisib = row.at("px_count_visib").get<int>();
  i.occluderAwareFraction = row.at("occluder_aware_fraction").get<double>();
  i.fraction = row.at("fraction").get<double>();
  i.fractionAtDelta = row.at("fraction_at_delta").get<std::vector<double>>();
  i.pxVisible = row.at("px_visible").get<int>();
  i.pxOccludedByLabelled = row.at("px_occluded_by_labelled").get<int>();
  i.pxOccludedByUnlabelled = row.at("px_occluded_by_unlabelled").get<int>();
  i.pxNoDepth = row.at("px_no_depth").get<int>();
  i.pxNoDepthOccluded = row.at("px_no_depth_occluded").get<int>();
  i.pxNoDepthGrazing = row.at("px_no_depth_grazing").get<int>();
  i.pxNoDepthShadow = row.at("px_no_depth_shadow").get<int>();
  i.pxNoDepthUncertain = row.at("px_no_depth_uncertain").get<int>();
  i.autoLabel = visibilityLabelFromString(row.at("auto_label").get<std::string>());
  i.needsReview = row.at("needs_review").get<bool>();
  i.reviewReason = row.at("review_reason").get<std::string>();
  return i;
}

// The joined rows as a result the report writers and the scoring take; scene indices point
// into `sceneNames`.
DatasetVisibility resultOf(const json& merged, std::vector<std::string>& sceneNames) {
  DatasetVisibility r;
  r.options.rule = visibilityRuleFromString(merged.at("rule").get<std::string>());
  r.options.policy = policyOf(merged.at("policy"));
  r.options.sensitivityDeltas.clear();
  // Only their whole millimetres are written (CSV column names), so /1000 loses nothing.
  for (const json& mm : merged.at("sensitivity_deltas_mm"))
    r.options.sensitivityDeltas.push_back(mm.get<double>() / 1000.0);
  for (const json& row : merged.at("instances")) {
    const int scene = row.at("scene").get<int>(), view = row.at("view").get<int>();
    if (r.views.empty() || r.views.back().sceneId != scene || r.views.back().viewId != view) {
      ViewResult v;
      v.sceneId = scene;
      v.viewId = view;
      const std::string name = row.at("scene_name").get<std::string>();
      if (sceneNames.empty() || sceneNames.back() != name) sceneNames.push_back(name);
      v.sceneIndex = sceneNames.size() - 1;
      r.views.push_back(std::move(v));
    }
    r.views.back().instances.push_back(instanceOf(row));
  }
  return r;
}

}  // namespace

int mergeVisibilityReports(const std::vector<fs::path>& files, const fs::path& out) {
  std::vector<ShardReport> shards;
  for (const fs::path& f : files)
    shards.push_back(readShardReport(f));
  std::vector<ShardRecord> records;
  for (const ShardReport& s : shards)
    records.push_back(s.record);
  const std::map<int, int> owner = checkShardSet(records);

  json merged = shards.front().doc;
  merged.erase("shard");
  merged.erase("accuracy");
  std::map<int, json> rowsOfScene;  // each scene's rows, as its shard wrote them
  std::size_t views = 0;
  int computed = 0, review = 0;
  double seconds = 0;
  json notes = json::array();
  try {
    for (const ShardReport& s : shards) {
      for (const json& row : s.doc.at("instances")) {
        const int scene = row.at("scene").get<int>();
        const auto at = owner.find(scene);
        if (at == owner.end() || at->second != s.record.shard.index)
          throw Error(s.record.file, "holds scene " + std::to_string(scene) +
                                         ", which is not in shard " + toString(s.record.shard));
        rowsOfScene[scene].push_back(row);
      }
      views += s.doc.at("views").get<std::size_t>();
      computed += s.doc.at("instances_computed").get<int>();
      review += s.doc.at("needs_review").get<int>();
      seconds += s.doc.at("seconds").get<double>();
      // Notes name the dataset's unusable meshes, which every shard sees alike: kept once.
      for (const json& n : s.doc.at("notes"))
        if (std::find(notes.begin(), notes.end(), n) == notes.end()) notes.push_back(n);
    }
    json rows = json::array();
    for (int scene : shards.front().record.runScenes)
      for (json& row : rowsOfScene[scene])
        rows.push_back(std::move(row));
    merged["instances"] = std::move(rows);
    merged["views"] = views;
    merged["instances_computed"] = computed;
    merged["needs_review"] = review;
    merged["seconds"] = seconds;
    merged["notes"] = notes;

    std::vector<std::string> sceneNames;
    const DatasetVisibility result = resultOf(merged, sceneNames);
    const AccuracyReport accuracy = scoreAccuracy(result);
    if (accuracy.instances > 0) merged["accuracy"] = accuracyJson(accuracy);
    writeTextAtomically(out, out.extension() == ".csv" ? visibilityReportCsv(sceneNames, result)
                                                       : merged.dump(2) + "\n");
  } catch (const json::exception& e) {
    throw Error(files.front(), std::string("merge visibility: a report is not valid: ") + e.what());
  }
  return int(views);
}

}  // namespace gts::cli
