#include "gts/eval/report_plots.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "gts/common/error.h"
#include "gts/common/numbers.h"
#include "gts/io/atomic_file.h"

namespace gts {

namespace {

constexpr int kWidth = 960, kHeight = 480;
constexpr int kLeft = 70, kRight = 200, kTop = 40, kBottom = 62;
const cv::Scalar kInk(40, 40, 40), kGrid(225, 225, 225);
// Blue, green, orange, red, purple (BGR), as the dashboard's default chart theme.
const cv::Scalar kColours[] = {
    {209, 156, 32}, {80, 190, 130}, {40, 165, 245}, {60, 70, 210}, {170, 100, 150}};

void text(cv::Mat& img, const std::string& s, cv::Point at, double scale = 0.45,
          bool centred = false) {
  int base = 0;
  const cv::Size size = cv::getTextSize(s, cv::FONT_HERSHEY_SIMPLEX, scale, 1, &base);
  if (centred) at.x -= size.width / 2;
  cv::putText(img, s, at, cv::FONT_HERSHEY_SIMPLEX, scale, kInk, 1, cv::LINE_AA);
}

// A "nice" upper bound for an axis: 1, 2 or 5 times a power of ten.
double niceMax(double v) {
  if (!(v > 0)) return 1;
  const double p = std::pow(10.0, std::floor(std::log10(v)));
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (v <= m * p) return m * p;
  return 10 * p;
}

std::string tickText(double v) {
  return std::abs(v - std::round(v)) < 1e-9 ? std::to_string(long(std::round(v)))
                                            : formatFixed(v, 2);
}

}  // namespace

void writePlotPng(const Plot& plot, const std::filesystem::path& file) {
  cv::Mat img(kHeight, kWidth, CV_8UC3, cv::Scalar(255, 255, 255));
  const cv::Rect area(kLeft, kTop, kWidth - kLeft - kRight, kHeight - kTop - kBottom);
  const bool bars = !plot.categories.empty();
  double yMax = plot.yMax;
  double xMax = 1;
  if (yMax <= 0) {
    for (const auto& row : plot.values)
      for (double v : row)
        yMax = std::max(yMax, v);
    for (const auto& line : plot.points)
      for (const auto& p : line)
        yMax = std::max(yMax, p.second);
    yMax = niceMax(yMax);
  }
  if (!bars)
    for (const auto& line : plot.points)
      for (const auto& p : line)
        xMax = std::max(xMax, p.first);
  auto yAt = [&](double v) { return area.y + area.height - int(area.height * v / yMax); };
  // Grid and y axis.
  for (int i = 0; i <= 5; ++i) {
    const double v = yMax * i / 5;
    const int y = yAt(v);
    cv::line(img, {area.x, y}, {area.x + area.width, y}, kGrid, 1);
    text(img, tickText(v), {8, y + 4});
  }
  cv::rectangle(img, area, kInk, 1);
  text(img, plot.title, {kWidth / 2, 24}, 0.55, true);
  text(img, plot.xLabel, {area.x + area.width / 2, kHeight - 12}, 0.45, true);
  text(img, plot.yLabel, {8, 16});
  if (bars) {
    const int groups = int(plot.categories.size());
    const int series = std::max<int>(1, int(plot.values.size()));
    const double groupWidth = double(area.width) / std::max(1, groups);
    const double barWidth = groupWidth * 0.8 / series;
    const int labelEvery = std::max(1, int(std::ceil(groups * 40.0 / area.width)));
    for (int g = 0; g < groups; ++g) {
      const double x0 = area.x + g * groupWidth + groupWidth * 0.1;
      for (int s = 0; s < int(plot.values.size()); ++s) {
        if (g >= int(plot.values[std::size_t(s)].size())) continue;
        const double v = plot.values[std::size_t(s)][std::size_t(g)];
        const int left = int(x0 + s * barWidth), right = int(x0 + (s + 1) * barWidth) - 1;
        cv::rectangle(img, cv::Point(left, yAt(v)), cv::Point(std::max(left, right), yAt(0)),
                      kColours[s % 5], cv::FILLED);
      }
      if (g % labelEvery == 0)
        text(img, plot.categories[std::size_t(g)],
             {int(area.x + (g + 0.5) * groupWidth), area.y + area.height + 18}, 0.4, true);
    }
  } else {
    auto xAt = [&](double v) { return area.x + int(area.width * v / xMax); };
    for (int i = 0; i <= 5; ++i) {
      const double v = xMax * i / 5;
      text(img, tickText(v), {xAt(v), area.y + area.height + 18}, 0.4, true);
    }
    for (int s = 0; s < int(plot.points.size()); ++s) {
      std::vector<cv::Point> line;
      for (const auto& p : plot.points[std::size_t(s)])
        line.emplace_back(xAt(p.first), yAt(p.second));
      if (line.size() > 1) cv::polylines(img, line, false, kColours[s % 5], 2, cv::LINE_AA);
      for (const cv::Point& p : line)
        cv::circle(img, p, 3, kColours[s % 5], cv::FILLED, cv::LINE_AA);
    }
  }
  // Legend.
  for (int s = 0; s < int(plot.series.size()); ++s) {
    const cv::Point at(kWidth - kRight + 14, kTop + 14 + 22 * s);
    cv::rectangle(img, at + cv::Point(0, -10), at + cv::Point(12, 2), kColours[s % 5], cv::FILLED);
    text(img, plot.series[std::size_t(s)], at + cv::Point(18, 0));
  }
  std::vector<unsigned char> png;
  if (!cv::imencode(".png", img, png)) throw Error(file, "cannot encode the plot as PNG");
  writeTextAtomically(file, std::string(png.begin(), png.end()));
}

void writeReportPlots(const std::filesystem::path& folder,
                      const std::vector<MethodLabelResult>& results,
                      const std::vector<MethodPoseAccuracy>& poses,
                      const std::vector<VisibilityHistogram>& visibilityByMethod) {
  for (LabelSet labels : {LabelSet::Original, LabelSet::Vis, LabelSet::Twenty})
    writeLabelSetPlots(folder, results, labels);
  writePosePlot(folder, poses);
  if (visibilityByMethod.empty() || results.empty()) return;
  Plot vis{"Visible fraction of the instances found and missed (Willow-Vis)",
           "visible fraction up to, %",
           "instances",
           {},
           {},
           {},
           {},
           0};
  const std::size_t bins = visibilityByMethod.front().detected.size();
  for (std::size_t b = 0; b < bins; ++b)
    vis.categories.push_back(std::to_string(100 * (b + 1) / bins));
  std::size_t m = 0;
  for (const MethodLabelResult& r : results) {
    if (r.labels != LabelSet::Vis || m >= visibilityByMethod.size()) continue;
    const VisibilityHistogram& h = visibilityByMethod[m++];
    vis.series.push_back("found, " + methodName(r));
    vis.values.emplace_back(h.detected.begin(), h.detected.end());
  }
  vis.series.push_back("missed, " + methodName(results.front()));
  vis.values.emplace_back(visibilityByMethod.front().missed.begin(),
                          visibilityByMethod.front().missed.end());
  writePlotPng(vis, folder / "visibility.png");
}

void writeLabelSetPlots(const std::filesystem::path& folder,
                        const std::vector<MethodLabelResult>& results, LabelSet labels) {
  const std::string labelName = paperName(labels);
  Plot perScene{"F-score per scene (" + labelName + ", leave-one-out thresholds)",
                "scene",
                "F",
                {},
                {},
                {},
                {},
                1.0};
  Plot curve{"Precision against recall over each method's threshold (" + labelName + ")",
             "recall",
             "precision",
             {},
             {},
             {},
             {},
             1.0};
  for (const MethodLabelResult& r : results) {
    if (r.labels != labels) continue;
    perScene.series.push_back(methodName(r));
    curve.series.push_back(methodName(r));
    if (perScene.categories.empty())
      for (const SceneChoice& s : r.scenes)
        perScene.categories.push_back(std::to_string(s.sceneId));
    std::vector<double> f;
    for (const SceneChoice& s : r.scenes)
      f.push_back(s.counts.f1());
    perScene.values.push_back(f);
    std::vector<std::pair<double, double>> pts;
    for (const CurvePoint& p : r.curve)
      pts.emplace_back(p.counts.recall(), p.counts.precision());
    curve.points.push_back(pts);
  }
  if (perScene.series.empty()) return;
  writePlotPng(perScene, folder / ("per_scene_f_" + std::string(toString(labels)) + ".png"));
  writePlotPng(curve, folder / ("precision_recall_" + std::string(toString(labels)) + ".png"));
}

void writePosePlot(const std::filesystem::path& folder,
                   const std::vector<MethodPoseAccuracy>& poses) {
  constexpr int kBins = 10;
  constexpr double kBinMm = 2.0;
  Plot pose{"Translation error of the true positives (Willow labels)",
            "translation error up to, mm",
            "true positives",
            {},
            {},
            {},
            {},
            0};
  for (int b = 0; b < kBins; ++b)
    pose.categories.push_back(b + 1 < kBins ? tickText((b + 1) * kBinMm)
                                            : ">" + tickText(b * kBinMm));
  for (const MethodPoseAccuracy& p : poses) {
    pose.series.push_back(methodName(p));
    std::vector<double> counts(kBins, 0);
    for (const TruePositivePose& t : p.accuracy.truePositives)
      ++counts[std::size_t(std::min(kBins - 1, int(1e3 * t.errors.translation / kBinMm)))];
    pose.values.push_back(counts);
  }
  if (!poses.empty()) writePlotPng(pose, folder / "pose_errors.png");
}

}  // namespace gts
