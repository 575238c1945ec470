#include "gts/eval/method_report.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <locale>
#include <nlohmann/json.hpp>
#include <sstream>

#include "gts/common/csv.h"
#include "gts/common/numbers.h"
#include "gts/eval/report_plots.h"
#include "gts/io/atomic_file.h"
#include "gts/io/staged_folder.h"

namespace gts {

namespace {

std::string rowName(const MethodLabelResult& r) {
  return std::string(paperName(r.labels)) + " [" + methodName(r) + "]";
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

struct PoseSummary {
  double translation, rotation, add, adds, mssd, mspd, vsd20;
};

PoseSummary summaryOf(const PoseAccuracy& a) {
  auto medianOf = [&](double PoseErrors::*field) {
    std::vector<double> v;
    for (const TruePositivePose& p : a.truePositives)
      v.push_back(p.errors.*field);
    return median(std::move(v));
  };
  return {medianOf(&PoseErrors::translation), medianOf(&PoseErrors::rotationDeg),
          medianOf(&PoseErrors::add),         medianOf(&PoseErrors::adds),
          medianOf(&PoseErrors::mssd),        medianOf(&PoseErrors::mspd),
          medianOf(&PoseErrors::vsd20)};
}

std::string markdown(const std::vector<MethodLabelResult>& results,
                     const std::vector<MethodPoseAccuracy>& poses, const std::string& source) {
  std::ostringstream md;
  md.imbue(std::locale::classic());
  md << "# Evaluation of " << source << "\n\n"
     << "Thresholds chosen per scene by leave-one-out: each scene is scored with the setting that "
        "has the highest F on all the other scenes.\n\n";
  if (std::any_of(results.begin(), results.end(),
                  [](const MethodLabelResult& r) { return r.variant.asDetected; }))
    md << "Rows with MCTS, and those marked as detected, are runs evaluated as they were "
          "detected: their own decisions (the global verification's, where it ran) under their "
          "own thresholds.\n\n";
  md << "| Method | Precision | Recall | F-score | TP | FP | FN |\n"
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
  if (!poses.empty()) {
    md << "\n## Pose accuracy of the true positives (Willow labels)\n\n"
       << "Medians over the true positives; average recalls as BOP 2019 defines them, over every "
          "counted instance.\n\n"
       << "| Method | TP | translation mm | rotation deg | ADD mm | ADD-S mm | MSSD mm | MSPD px | "
          "VSD (20 mm) | AR_VSD | AR_MSSD | AR_MSPD | AR | ADD < 0.1 d | ADD-S < 0.1 d |\n"
       << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (const MethodPoseAccuracy& p : poses) {
      const PoseSummary m = summaryOf(p.accuracy);
      md << "| " << methodName(p) << " | " << p.accuracy.truePositives.size() << " | "
         << formatFixed(1e3 * m.translation, 1) << " | " << formatFixed(m.rotation, 1) << " | "
         << formatFixed(1e3 * m.add, 1) << " | " << formatFixed(1e3 * m.adds, 1) << " | "
         << formatFixed(1e3 * m.mssd, 1) << " | " << formatFixed(m.mspd, 1) << " | "
         << formatFixed(m.vsd20, 3) << " | " << formatFixed(p.accuracy.arVsd, 3) << " | "
         << formatFixed(p.accuracy.arMssd, 3) << " | " << formatFixed(p.accuracy.arMspd, 3) << " | "
         << formatFixed(p.accuracy.ar, 3) << " | " << formatFixed(p.accuracy.addRecall, 3) << " | "
         << formatFixed(p.accuracy.addsRecall, 3) << " |\n";
    }
  }
  md << "\n## Plots\n\n![F per scene, Willow-Vis](per_scene_f_vis.png)\n\n"
     << "![Precision against recall, Willow-Vis](precision_recall_vis.png)\n\n";
  if (!poses.empty()) md << "![Translation errors of the true positives](pose_errors.png)\n\n";
  md << "Also `per_scene_f_original.png`, `per_scene_f_twenty.png` and their precision-recall "
        "plots; `visibility.png` when the visible fractions are known.\n";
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

std::string methodName(detect::BlendMethod method, const RunVariant& v) {
  std::string name = paperName(method);
  if (v.verify == detect::VerifyMethod::Mcts)
    return name + (v.declaredOnly ? " + MCTS on the declared" : " + MCTS") +
           (v.physics ? " + physics" : "");
  return v.asDetected ? name + ", as detected" : name;
}

std::string methodName(const MethodLabelResult& r) {
  return methodName(r.method, r.variant);
}

std::string methodName(const MethodPoseAccuracy& p) {
  return methodName(p.method, p.variant);
}

std::string verificationKey(const RunVariant& v) {
  if (v.verify == detect::VerifyMethod::None) return "none";
  return std::string(detect::toString(v.verify)) + (v.declaredOnly ? "-declared" : "") +
         (v.physics ? "+physics" : "");
}

const char* thresholdsKey(const RunVariant& v) {
  return v.asDetected ? "as-detected" : "leave-one-out";
}

std::string methodTableText(const std::vector<MethodLabelResult>& results) {
  std::ostringstream out;
  out.imbue(std::locale::classic());
  out << std::left << std::setw(60) << "method" << std::right << std::setw(10) << "precision"
      << std::setw(9) << "recall" << std::setw(9) << "F" << std::setw(7) << "TP" << std::setw(7)
      << "FP" << std::setw(7) << "FN"
      << "\n";
  for (const MethodLabelResult& r : results)
    out << std::left << std::setw(60) << rowName(r) << std::right << std::setw(10)
        << formatFixed(r.total.precision(), 4) << std::setw(9) << formatFixed(r.total.recall(), 4)
        << std::setw(9) << formatFixed(r.total.f1(), 4) << std::setw(7) << r.total.truePositives
        << std::setw(7) << r.total.falsePositives << std::setw(7) << r.total.falseNegatives << "\n";
  return out.str();
}

std::string poseTableText(const std::vector<MethodPoseAccuracy>& poses) {
  std::ostringstream out;
  out.imbue(std::locale::classic());
  out << std::left << std::setw(46) << "poses" << std::right << std::setw(6) << "TP" << std::setw(8)
      << "t mm" << std::setw(8) << "R deg" << std::setw(8) << "ADD" << std::setw(8) << "ADD-S"
      << std::setw(8) << "MSSD" << std::setw(8) << "MSPD" << std::setw(8) << "VSD20" << std::setw(8)
      << "AR" << std::setw(9) << "ADD.1d" << std::setw(9) << "ADDS.1d"
      << "\n";
  for (const MethodPoseAccuracy& p : poses) {
    const PoseSummary m = summaryOf(p.accuracy);
    out << std::left << std::setw(46) << methodName(p) << std::right << std::setw(6)
        << p.accuracy.truePositives.size() << std::setw(8) << formatFixed(1e3 * m.translation, 1)
        << std::setw(8) << formatFixed(m.rotation, 1) << std::setw(8) << formatFixed(1e3 * m.add, 1)
        << std::setw(8) << formatFixed(1e3 * m.adds, 1) << std::setw(8)
        << formatFixed(1e3 * m.mssd, 1) << std::setw(8) << formatFixed(m.mspd, 1) << std::setw(8)
        << formatFixed(m.vsd20, 3) << std::setw(8) << formatFixed(p.accuracy.ar, 3) << std::setw(9)
        << formatFixed(p.accuracy.addRecall, 3) << std::setw(9)
        << formatFixed(p.accuracy.addsRecall, 3) << "\n";
  }
  return out.str();
}

std::string methodReportJson(const std::vector<MethodLabelResult>& results,
                             const std::vector<MethodPoseAccuracy>& poses,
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
         {"verification", verificationKey(r.variant)},
         {"thresholds", thresholdsKey(r.variant)},
         {"leave_one_out", countsJson(r.total)},
         {"tuned_on_all",
          {{"setting", settingJson(r.bestOverall)}, {"counts", countsJson(r.bestOverallTotal)}}},
         {"scenes", scenes}});
  }
  nlohmann::json poseRows = nlohmann::json::array();
  for (const MethodPoseAccuracy& p : poses) {
    const PoseSummary m = summaryOf(p.accuracy);
    poseRows.push_back({{"method", detect::toString(p.method)},
                        {"verification", verificationKey(p.variant)},
                        {"thresholds", thresholdsKey(p.variant)},
                        {"true_positives", p.accuracy.truePositives.size()},
                        {"targets", p.accuracy.targets},
                        {"median",
                         {{"translation_m", m.translation},
                          {"rotation_deg", m.rotation},
                          {"add_m", m.add},
                          {"adds_m", m.adds},
                          {"mssd_m", m.mssd},
                          {"mspd_px", m.mspd},
                          {"vsd_20mm", m.vsd20}}},
                        {"mssd_recall", p.accuracy.mssdRecall},
                        {"mspd_recall", p.accuracy.mspdRecall},
                        {"vsd_recall", p.accuracy.vsdRecall},
                        {"ar_vsd", p.accuracy.arVsd},
                        {"ar_mssd", p.accuracy.arMssd},
                        {"ar_mspd", p.accuracy.arMspd},
                        {"ar", p.accuracy.ar},
                        {"add_recall_0.1d", p.accuracy.addRecall},
                        {"adds_recall_0.1d", p.accuracy.addsRecall}});
  }
  return nlohmann::json{{"format", "gtstudio-evaluation"},
                        {"version", 1},
                        {"source", source},
                        {"methods", rows},
                        {"poses", poseRows}}
             .dump(1) +
         "\n";
}

namespace {

std::string failuresCsv(const std::vector<MethodLabelResult>& results,
                        const std::vector<std::vector<Failure>>& failures) {
  std::ostringstream out;
  out.imbue(std::locale::classic());
  out << "label_set,method,verification,thresholds,kind,scene_id,im_id,obj_id,true_obj_id,"
         "on_imposter,visible_fraction,score,why\n";
  for (std::size_t r = 0; r < results.size() && r < failures.size(); ++r)
    for (const Failure& f : failures[r]) {
      const bool fp = f.kind == Failure::Kind::FalsePositive;
      out << paperName(results[r].labels) << "," << detect::toString(results[r].method) << ","
          << verificationKey(results[r].variant) << "," << thresholdsKey(results[r].variant) << ","
          << (fp ? "fp" : "fn") << "," << f.sceneId << "," << f.viewId << "," << f.objectId << ","
          << f.trueObjectId << "," << (f.onImposter ? 1 : 0) << ","
          << (std::isfinite(f.visibleFraction) ? formatFixed(f.visibleFraction, 4) : "") << ","
          << (fp && std::isfinite(f.score) ? formatFixed(f.score, 6) : "") << "," << csvField(f.why)
          << "\n";
    }
  return out.str();
}

}  // namespace

void writeMethodReport(const std::filesystem::path& folder,
                       const std::vector<MethodLabelResult>& results,
                       const std::vector<MethodPoseAccuracy>& poses,
                       const std::vector<VisibilityHistogram>& visibility,
                       const std::vector<std::vector<Failure>>& failures, const std::string& source,
                       bool force) {
  StagedFolder staged(folder, force, "report");
  if (!failures.empty())
    writeTextAtomically(staged.path() / "failures.csv", failuresCsv(results, failures));
  writeTextAtomically(staged.path() / "report.md", markdown(results, poses, source));
  std::ostringstream poseRows;
  poseRows.imbue(std::locale::classic());
  poseRows << "method,verification,thresholds,scene_id,im_id,obj_id,translation_m,rotation_deg,add_"
              "m,adds_m,mssd_m,"
              "mspd_px,vsd_20mm,diameter_m\n";
  for (const MethodPoseAccuracy& p : poses)
    for (const TruePositivePose& t : p.accuracy.truePositives) {
      const PoseErrors& e = t.errors;
      poseRows << detect::toString(p.method) << "," << verificationKey(p.variant) << ","
               << thresholdsKey(p.variant) << "," << t.sceneId << "," << t.viewId << ","
               << t.objectId << "," << formatFixed(e.translation, 6) << ","
               << formatFixed(e.rotationDeg, 4) << "," << formatFixed(e.add, 6) << ","
               << formatFixed(e.adds, 6) << "," << formatFixed(e.mssd, 6) << ","
               << formatFixed(e.mspd, 3) << "," << formatFixed(e.vsd20, 4) << ","
               << formatFixed(e.diameter, 6) << "\n";
    }
  writeTextAtomically(staged.path() / "poses.csv", poseRows.str());
  std::ostringstream methods, scenes;
  methods.imbue(std::locale::classic());
  scenes.imbue(std::locale::classic());
  methods << "label_set,method,verification,thresholds,precision,recall,f,tp,fp,fn,ignored\n";
  scenes << "label_set,method,verification,thresholds,scene_id,r_color,blend_threshold,precision,"
            "recall,f,tp,"
            "fp,fn\n";
  for (const MethodLabelResult& r : results) {
    methods << paperName(r.labels) << "," << detect::toString(r.method) << ","
            << verificationKey(r.variant) << "," << thresholdsKey(r.variant) << ","
            << formatFixed(r.total.precision(), 6) << "," << formatFixed(r.total.recall(), 6) << ","
            << formatFixed(r.total.f1(), 6) << "," << r.total.truePositives << ","
            << r.total.falsePositives << "," << r.total.falseNegatives << "," << r.total.ignored
            << "\n";
    for (const SceneChoice& s : r.scenes)
      scenes << paperName(r.labels) << "," << detect::toString(r.method) << ","
             << verificationKey(r.variant) << "," << thresholdsKey(r.variant) << "," << s.sceneId
             << "," << formatFixed(s.setting.rColor, 4) << ","
             << formatFixed(s.setting.blendThreshold, 6) << ","
             << formatFixed(s.counts.precision(), 6) << "," << formatFixed(s.counts.recall(), 6)
             << "," << formatFixed(s.counts.f1(), 6) << "," << s.counts.truePositives << ","
             << s.counts.falsePositives << "," << s.counts.falseNegatives << "\n";
  }
  writeTextAtomically(staged.path() / "methods.csv", methods.str());
  writeTextAtomically(staged.path() / "scenes.csv", scenes.str());
  writeTextAtomically(staged.path() / "report.json", methodReportJson(results, poses, source));
  writeReportPlots(staged.path(), results, poses, visibility);
  staged.commit();
}

}  // namespace gts
