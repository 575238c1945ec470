#pragma once
// The methods' figures as the paper lays them out (Tables V and IX: one row per label set and
// method, precision / recall / F), with the thresholds leave-one-out chose per scene, as text for
// a terminal and as a report folder: report.md (the tables), methods.csv, scenes.csv, poses.csv
// (every true positive's pose errors), failures.csv (every false positive and negative),
// report.json (everything, for machines) and the plots as PNG (report_plots.h).
#include <filesystem>
#include <string>
#include <vector>

#include "gts/eval/failures.h"
#include "gts/eval/method_evaluation.h"
#include "gts/eval/pose_accuracy.h"

namespace gts {

// The pose accuracy of one method's true positives (under the Willow labels).
struct MethodPoseAccuracy {
  detect::BlendMethod method = detect::BlendMethod::None;
  RunVariant variant;
  PoseAccuracy accuracy;
};

// "Willow", "Willow-Vis", "Willow-20".
const char* paperName(LabelSet labels);
// "no blending", "blending", "blending+mf".
const char* paperName(detect::BlendMethod method);
// The method with how it was run: "blending", "blending + MCTS", "no blending + MCTS + physics",
// "no blending + MCTS on the declared + physics", "blending, as detected".
std::string methodName(detect::BlendMethod method, const RunVariant& variant);
std::string methodName(const MethodLabelResult& r);
std::string methodName(const MethodPoseAccuracy& p);
// For files: "none", "mcts", "mcts+physics", "mcts-declared", "mcts-declared+physics".
std::string verificationKey(const RunVariant& variant);
// For files: "leave-one-out" or "as-detected".
const char* thresholdsKey(const RunVariant& variant);

// Aligned rows "Willow-Vis [blending+mf]  0.9882  0.8982  0.9386  (TP FP FN)".
std::string methodTableText(const std::vector<MethodLabelResult>& results);
// Aligned rows of median pose errors and average recalls, one per method.
std::string poseTableText(const std::vector<MethodPoseAccuracy>& poses);
// The whole report as one JSON document.
std::string methodReportJson(const std::vector<MethodLabelResult>& results,
                             const std::vector<MethodPoseAccuracy>& poses,
                             const std::string& source);
// Writes the report folder, staged and renamed into place (an existing non-empty folder only
// with `force`). Throws gts::Error naming the folder.
// With each method's visibility histogram under the Willow-Vis labels (results' order; may be
// empty), the plots of report_plots.h too. With `failures` (one list per result, in results'
// order; may be empty), failures.csv: every false positive and false negative of every row,
// what the GUI's failure browser lists.
void writeMethodReport(const std::filesystem::path& folder,
                       const std::vector<MethodLabelResult>& results,
                       const std::vector<MethodPoseAccuracy>& poses,
                       const std::vector<VisibilityHistogram>& visibility,
                       const std::vector<std::vector<Failure>>& failures, const std::string& source,
                       bool force);

}  // namespace gts
