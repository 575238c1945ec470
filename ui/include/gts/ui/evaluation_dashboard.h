#pragma once
// The evaluation dashboard: per label set and method, precision, recall and F laid out like the
// paper's Tables V and IX (thresholds by leave-one-out), and as charts: F per scene, precision
// against recall over each method's threshold, the confusion of declared and true objects, the
// pose errors of the true positives, and the visible fractions of found and missed instances.
#include <QWidget>
#include <memory>

#include "gts/eval/matching.h"

class QComboBox;
class QLabel;
class QTabWidget;
class QTableWidget;
namespace QtCharts {
class QChartView;
}

namespace gts::ui {

struct EvaluationReport;

class EvaluationDashboard : public QWidget {
  Q_OBJECT
 public:
  explicit EvaluationDashboard(QWidget* parent = nullptr);
  // Tall enough for a chart or a few thumbnails when its dock first opens.
  QSize sizeHint() const override { return {900, 420}; }
  void setReport(std::shared_ptr<const EvaluationReport> report);
  void clear(const QString& message);
  // The label set the per-scene, curve, confusion and visibility tabs show.
  void setLabelSet(LabelSet labels);

  QTabWidget* tabs() const { return tabs_; }
  QTableWidget* methodTable() const { return methods_; }
  QTableWidget* poseTable() const { return poses_; }
  QTableWidget* confusionTable() const { return confusion_; }
  QtCharts::QChartView* sceneChart() const { return perScene_; }
  QtCharts::QChartView* curveChart() const { return curve_; }
  QtCharts::QChartView* poseChart() const { return poseChart_; }
  QtCharts::QChartView* visibilityChart() const { return visibility_; }

 private:
  void refill();
  void fillMethods();
  void fillPerScene();
  void fillCurve();
  void fillConfusion();
  void fillPoses();
  void fillVisibility();

  std::shared_ptr<const EvaluationReport> report_;
  QLabel* note_;
  QComboBox* labels_;
  QTabWidget* tabs_;
  QTableWidget *methods_, *poses_, *confusion_;
  QtCharts::QChartView *perScene_, *curve_, *poseChart_, *visibility_;
};

}  // namespace gts::ui
