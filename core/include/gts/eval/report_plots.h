#pragma once
// The evaluation report's plots as PNG images, drawn with OpenCV (the report is written by the
// CLI, which has no Qt): F per scene per method, precision against recall over each method's
// threshold, the translation errors of the true positives, and the visible fractions of the
// instances found and missed. The GUI's dashboard shows the same figures with Qt Charts.
#include <filesystem>
#include <string>
#include <vector>

#include "gts/eval/failures.h"
#include "gts/eval/method_report.h"

namespace gts {

// One plot: grouped bars (one group per category, one bar per series) or lines through points.
struct Plot {
  std::string title, xLabel, yLabel;
  std::vector<std::string> series;          // legend names
  std::vector<std::string> categories;      // bars: one label per group
  std::vector<std::vector<double>> values;  // bars: [series][category]
  // lines: [series] of (x, y) points
  std::vector<std::vector<std::pair<double, double>>> points;
  double yMax = 0;  // 0: from the data
};

// Draws a bar plot (categories set) or a line plot (points set) into a PNG. Throws gts::Error
// naming the file when it cannot be written.
void writePlotPng(const Plot& plot, const std::filesystem::path& file);

// The report's plots, written into `folder`: per label set (original, vis, twenty) F per scene
// (per_scene_f_vis.png, ...) and precision against recall (precision_recall_vis.png, ...); the
// pose errors (pose_errors.png); and, given each method's histogram under the Willow-Vis labels
// (in the order of its results), the visible fractions of found and missed (visibility.png).
void writeReportPlots(const std::filesystem::path& folder,
                      const std::vector<MethodLabelResult>& results,
                      const std::vector<MethodPoseAccuracy>& poses,
                      const std::vector<VisibilityHistogram>& visibilityByMethod);
// The two plots of one label set, and the pose-error plot, on their own (writeReportPlots's
// parts).
void writeLabelSetPlots(const std::filesystem::path& folder,
                        const std::vector<MethodLabelResult>& results, LabelSet labels);
void writePosePlot(const std::filesystem::path& folder,
                   const std::vector<MethodPoseAccuracy>& poses);

}  // namespace gts
