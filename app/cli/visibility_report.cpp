#include "visibility_report.h"
#include "gts/common/numbers.h"

#include <cmath>
#include <locale>
#include <nlohmann/json.hpp>
#include <sstream>

namespace gts::cli {

namespace {

std::string fixed(double v) {
  return formatFixed(v, 6);
}

int mm(double metres) {
  return static_cast<int>(std::lround(metres * 1000));
}

// RFC 4180 quoting, for the free-text reason.
std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s)
    out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

nlohmann::json ruleJson(const RuleAccuracy& a) {
  auto binary = [](const BinaryCounts& b) {
    return nlohmann::json{{"accuracy", b.accuracy()},
                          {"true_positive", b.truePositive},
                          {"false_positive", b.falsePositive},
                          {"false_negative", b.falseNegative},
                          {"true_negative", b.trueNegative}};
  };
  nlohmann::json confusion = nlohmann::json::array();
  for (const auto& [labels, n] : a.labelConfusion)
    confusion.push_back(
        {{"source", toString(labels.first)}, {"computed", toString(labels.second)}, {"count", n}});
  return {{"mean_abs_error", a.meanAbsError},
          {"max_abs_error", a.maxAbsError},
          {"fully_occluded", binary(a.fullyOccluded)},
          {"willow20", binary(a.willow20)},
          {"label_confusion", confusion}};
}

}  // namespace

std::vector<std::string> sceneNamesOf(const Dataset& dataset) {
  std::vector<std::string> names;
  for (const SceneInfo& s : dataset.scenes())
    names.push_back(s.name);
  return names;
}

std::string visibilityReportCsv(const std::vector<std::string>& sceneNames,
                                const DatasetVisibility& result) {
  std::ostringstream out;
  out.imbue(std::locale::classic());  // no digit grouping, whatever the global locale
  out << "scene,scene_name,view,object,k,source_fraction,bop_fraction,occluder_aware_fraction";
  for (double d : result.options.sensitivityDeltas)
    out << ",fraction_" << mm(d) << "mm";
  out << ",px_count_all,px_visible,px_occluded_labelled,px_occluded_unlabelled,px_no_depth,"
         "px_no_depth_occluded,px_no_depth_grazing,px_no_depth_shadow,px_no_depth_uncertain,auto_"
         "label,needs_review,"
         "review_reason\n";
  for (const ViewResult& v : result.views) {
    for (const InstanceResult& i : v.instances) {
      out << v.sceneId << "," << quoted(sceneNames.at(v.sceneIndex)) << "," << v.viewId << ","
          << i.objectId << "," << i.instanceIndex << ","
          << (i.sourceFraction ? fixed(*i.sourceFraction) : "") << ",";
      if (i.computed) {
        out << fixed(i.bop.visibFract) << "," << fixed(i.occluderAwareFraction);
        for (double f : i.fractionAtDelta)
          out << "," << fixed(f);
        out << "," << i.bop.pxCountAll << "," << i.pxVisible << "," << i.pxOccludedByLabelled << ","
            << i.pxOccludedByUnlabelled << "," << i.pxNoDepth << "," << i.pxNoDepthOccluded << ","
            << i.pxNoDepthGrazing << "," << i.pxNoDepthShadow << "," << i.pxNoDepthUncertain;
        out << "," << toString(i.autoLabel) << "," << (i.needsReview ? 1 : 0) << ","
            << quoted(i.reviewReason) << "\n";
      } else {
        out << ",";
        for (std::size_t k = 0; k < result.options.sensitivityDeltas.size(); ++k)
          out << ",";
        out << ",,,,,,,,";
        out << ",,0," << quoted("not computed: the object has no mesh") << "\n";
      }
    }
  }
  return out.str();
}

nlohmann::json accuracyJson(const AccuracyReport& accuracy) {
  return {{"instances", accuracy.instances},
          {"bop", ruleJson(accuracy.bop)},
          {"occluder_aware", ruleJson(accuracy.occluderAware)},
          {"review",
           {{"flagged", accuracy.review.flagged},
            {"label_errors", accuracy.review.labelErrors},
            {"flagged_errors", accuracy.review.flaggedErrors},
            {"recall", accuracy.review.recall()},
            {"share", accuracy.review.share()}}},
          {"targets_met",
           {{"mae", accuracy.maeMet()},
            {"fully_occluded", accuracy.fullyOccludedMet()},
            {"willow20", accuracy.willow20Met()},
            {"review_recall", accuracy.reviewRecallMet()},
            {"review_share", accuracy.reviewShareMet()}}}};
}

std::string visibilityReportJson(const Dataset& dataset, const DatasetVisibility& result,
                                 const AccuracyReport& accuracy, const ReportShard& shard) {
  const std::vector<std::string> sceneNames = sceneNamesOf(dataset);
  nlohmann::json deltas = nlohmann::json::array();
  for (double d : result.options.sensitivityDeltas)
    deltas.push_back(d * 1000);
  nlohmann::json rows = nlohmann::json::array();
  for (const ViewResult& v : result.views) {
    for (const InstanceResult& i : v.instances) {
      nlohmann::json row = {
          {"scene", v.sceneId},        {"scene_name", sceneNames.at(v.sceneIndex)},
          {"view", v.viewId},          {"object", i.objectId},
          {"k", i.instanceIndex},      {"computed", i.computed},
          {"source_fraction", nullptr}};
      if (i.sourceFraction) row["source_fraction"] = *i.sourceFraction;
      if (i.computed) {
        row["bop_fraction"] = i.bop.visibFract;
        row["occluder_aware_fraction"] = i.occluderAwareFraction;
        row["fraction"] = i.fraction;
        row["fraction_at_delta"] = i.fractionAtDelta;
        row["px_count_all"] = i.bop.pxCountAll;
        row["px_count_valid"] = i.bop.pxCountValid;
        row["px_count_visib"] = i.bop.pxCountVisib;
        row["px_occluded_by_labelled"] = i.pxOccludedByLabelled;
        row["px_occluded_by_unlabelled"] = i.pxOccludedByUnlabelled;
        row["px_visible"] = i.pxVisible;
        row["px_no_depth"] = i.pxNoDepth;
        row["px_no_depth_occluded"] = i.pxNoDepthOccluded;
        row["px_no_depth_grazing"] = i.pxNoDepthGrazing;
        row["px_no_depth_shadow"] = i.pxNoDepthShadow;
        row["px_no_depth_uncertain"] = i.pxNoDepthUncertain;
        row["auto_label"] = toString(i.autoLabel);
        row["needs_review"] = i.needsReview;
        row["review_reason"] = i.reviewReason;
      }
      rows.push_back(row);
    }
  }
  const LabelPolicy& p = result.options.policy;
  nlohmann::json policy = {{"fully_occluded_below", p.fullyOccludedBelow},
                           {"partial_below", p.partialBelow},
                           {"willow20_threshold", p.twentyThreshold},
                           {"review_margin", p.reviewMargin}};
  if (p.ignore) policy["ignore_band"] = {p.ignore->from, p.ignore->to};
  nlohmann::json j = {{"dataset", dataset.root().string()},
                      {"rule", toString(result.options.rule)},
                      {"delta_mm", result.options.delta * 1000},
                      {"sensitivity_deltas_mm", deltas},
                      {"fill_radius", result.options.fillRadius},
                      {"grazing_deg", result.options.grazingDeg},
                      {"policy", policy},
                      {"views", result.views.size()},
                      {"instances_computed", result.instanceCount()},
                      {"needs_review", result.needsReviewCount()},
                      {"seconds", result.seconds},
                      {"notes", result.notes},
                      {"instances", rows}};
  if (accuracy.instances > 0) j["accuracy"] = accuracyJson(accuracy);
  // Only a shard says so (and lists its scenes): a single run's report stays as it was.
  if (!shard.shard.whole())
    j["shard"] = {{"index", shard.shard.index},
                  {"count", shard.shard.count},
                  {"scenes", shard.shardScenes},
                  {"run_scenes", shard.runScenes}};
  return j.dump(2) + "\n";
}

}  // namespace gts::cli
