#include "gts/eval/method_report.h"

#include <iomanip>
#include <locale>
#include <nlohmann/json.hpp>
#include <sstream>

#include "gts/common/numbers.h"
#include "gts/io/atomic_file.h"
#include "gts/io/staged_folder.h"

namespace gts {

namespace {

std::string rowName(const MethodLabelResult& r) {
  return std::string(paperName(r.labels)) + " [" + paperName(r.method) + "]";
}

std::string settingText(const MethodLabelResult& r, const ThresholdSetting& s) {
  std::string t = "r_color " + formatFixed(s.rColor, 2);
  if (r.method != detect::BlendMethod::None) t += ", blend " + formatFixed(s.blendThreshold, 3);
  return t;
}

nlohmann::json countsJson(const Counts& c) {
  return {{"tp", c.truePositives},
          {"fp", c.falsePositives},
          {"fn", c.falseNegatives},
          {"ignored", c.ignored},
          {"precision", c.precision()},
          {"recall", c.recall()},
          {"f", c.f1()}};
}

nlohmann::json settingJson(const ThresholdSetting& s) {
  return {{"r_color", s.rColor}, {"blend_threshold", s.blendThreshold}};
}

std::string markdown(const std::vector<MethodLabelResult>& results, const std::string& source) {
  std::ostringstream md;
  md.imbue(std::locale::classic());
  md << "# Evaluation of " << source << "\n\n"
     << "Thresholds chosen per scene by leave-one-out: each scene is scored with the setting that "
        "has the highest F on all the other scenes.\n\n"
     << "| Method | Precision | Recall | F-score | TP | FP | FN |\n"
     << "|---|---|---|---|---|---|---|\n";
  for (const MethodLabelResult& r : results)
    md << "| " << rowName(r) << " | " << formatFixed(r.total.precision(), 4) << " | "
       << formatFixed(r.total.recall(), 4) << " | " << formatFixed(r.total.f1(), 4) << " | "
       << r.total.truePositives << " | " << r.total.falsePositives << " | "
       << r.total.falseNegatives << " |\n";
  md << "\nFor reference, tuned on every scene at once (what leave-one-out avoids):\n\n"
     << "| Method | F-score | Setting |\n|---|---|---|\n";
  for (const MethodLabelResult& r : results)
    md << "| " << rowName(r) << " | " << formatFixed(r.bestOverallTotal.f1(), 4) << " | "
       << settingText(r, r.bestOverall) << " |\n";
  md << "\n## Per scene\n\n| Method | Scene | F-score | Chosen on the other scenes |\n"
     << "|---|---|---|---|\n";
  for (const MethodLabelResult& r : results)
    for (const SceneChoice& s : r.scenes)
      md << "| " << rowName(r) << " | " << s.sceneId << " | " << formatFixed(s.counts.f1(), 4)
         << " | " << settingText(r, s.setting) << " |\n";
  return md.str();
}

}  // namespace

const char* paperName(LabelSet labels) {
  switch (labels) {
    case LabelSet::Original:
      return "Willow";
    case LabelSet::Vis:
      return "Willow-Vis";
    case LabelSet::Twenty:
      return "Willow-20";
  }
  return "?";
}

const char* paperName(detect::BlendMethod method) {
  return method == detect::BlendMethod::None ? "no blending" : detect::toString(method);
}

std::string methodTableText(const std::vector<MethodLabelResult>& results) {
  std::ostringstream out;
  out.imbue(std::locale::classic());
  out << std::left << std::setw(28) << "method" << std::right << std::setw(10) << "precision"
      << std::setw(9) << "recall" << std::setw(9) << "F" << std::setw(7) << "TP" << std::setw(7)
      << "FP" << std::setw(7) << "FN"
      << "\n";
  for (const MethodLabelResult& r : results)
    out << std::left << std::setw(28) << rowName(r) << std::right << std::setw(10)
        << formatFixed(r.total.precision(), 4) << std::setw(9) << formatFixed(r.total.recall(), 4)
        << std::setw(9) << formatFixed(r.total.f1(), 4) << std::setw(7) << r.total.truePositives
        << std::setw(7) << r.total.falsePositives << std::setw(7) << r.total.falseNegatives << "\n";
  return out.str();
}

std::string methodReportJson(const std::vector<MethodLabelResult>& results,
                             const std::string& source) {
  nlohmann::json rows = nlohmann::json::array();
  for (const MethodLabelResult& r : results) {
    nlohmann::json scenes = nlohmann::json::array();
    for (const SceneChoice& s : r.scenes)
      scenes.push_back({{"scene_id", s.sceneId},
                        {"name", s.name},
                        {"setting", settingJson(s.setting)},
                        {"counts", countsJson(s.counts)}});
    rows.push_back(
        {{"labels", toString(r.labels)},
         {"label_set", paperName(r.labels)},
         {"method", detect::toString(r.method)},
         {"leave_one_out", countsJson(r.total)},
         {"tuned_on_all",
          {{"setting", settingJson(r.bestOverall)}, {"counts", countsJson(r.bestOverallTotal)}}},
         {"scenes", scenes}});
  }
  return nlohmann::json{{"format", "gtstudio-evaluation"},
                        {"version", 1},
                        {"source", source},
                        {"methods", rows}}
             .dump(1) +
         "\n";
}

void writeMethodReport(const std::filesystem::path& folder,
                       const std::vector<MethodLabelResult>& results, const std::string& source,
                       bool force) {
  StagedFolder staged(folder, force, "report");
  writeTextAtomically(staged.path() / "report.md", markdown(results, source));
  std::ostringstream methods, scenes;
  methods.imbue(std::locale::classic());
  scenes.imbue(std::locale::classic());
  methods << "label_set,method,precision,recall,f,tp,fp,fn,ignored\n";
  scenes << "label_set,method,scene_id,r_color,blend_threshold,precision,recall,f,tp,fp,fn\n";
  for (const MethodLabelResult& r : results) {
    methods << paperName(r.labels) << "," << detect::toString(r.method) << ","
            << formatFixed(r.total.precision(), 6) << "," << formatFixed(r.total.recall(), 6) << ","
            << formatFixed(r.total.f1(), 6) << "," << r.total.truePositives << ","
            << r.total.falsePositives << "," << r.total.falseNegatives << "," << r.total.ignored
            << "\n";
    for (const SceneChoice& s : r.scenes)
      scenes << paperName(r.labels) << "," << detect::toString(r.method) << "," << s.sceneId << ","
             << formatFixed(s.setting.rColor, 4) << "," << formatFixed(s.setting.blendThreshold, 6)
             << "," << formatFixed(s.counts.precision(), 6) << ","
             << formatFixed(s.counts.recall(), 6) << "," << formatFixed(s.counts.f1(), 6) << ","
             << s.counts.truePositives << "," << s.counts.falsePositives << ","
             << s.counts.falseNegatives << "\n";
  }
  writeTextAtomically(staged.path() / "methods.csv", methods.str());
  writeTextAtomically(staged.path() / "scenes.csv", scenes.str());
  writeTextAtomically(staged.path() / "report.json", methodReportJson(results, source));
  staged.commit();
}

}  // namespace gts
