#pragma once
// What the evaluation job hands the dashboard and the failure browser: the paper's three methods
// evaluated from the loaded run (with leave-one-out thresholds and pose errors), and the loaded
// results as the window scores them - their failures, with a thumbnail each, the confusion of
// objects and the visible fractions of found and missed instances, per label set.
#include <QImage>
#include <QString>
#include <array>
#include <map>
#include <tuple>
#include <vector>

#include "gts/eval/failures.h"
#include "gts/eval/method_report.h"

namespace gts::ui {

constexpr int kLabelSets = 3;  // Willow, Willow-Vis, Willow-20 (LabelSet order)

struct EvaluationReport {
  std::vector<MethodLabelResult> methods;                 // empty without a built-in run
  std::vector<MethodPoseAccuracy> poses;                  // per method, Willow labels
  QString methodsNote;                                    // why methods are missing, when they are
  std::array<std::vector<Failure>, kLabelSets> failures;  // of the loaded results
  std::array<ConfusionMatrix, kLabelSets> confusion;
  std::array<VisibilityHistogram, kLabelSets> visibility;
  // (kind, sceneId, viewId, index) -> a crop of the view's image around the failure.
  using ThumbKey = std::tuple<int, int, int, int>;
  std::map<ThumbKey, QImage> thumbnails;
  std::map<int, QString> objectNames;
  static ThumbKey keyOf(const Failure& f) { return {int(f.kind), f.sceneId, f.viewId, f.index}; }
};

}  // namespace gts::ui
