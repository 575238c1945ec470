#pragma once
// The Evaluation menu: evaluates the paper's three methods (no blending, blending, blending+mf)
// on the loaded built-in run - each method's thresholds chosen per scene by leave-one-out - with
// the pose errors of their true positives, and lists every failure of the loaded results, as a
// background job (Evaluate: progress, Cancel); the dashboard and the failure browser show the
// result. Activating a failure shows its view with the hypothesis or the missed instance
// selected.
#include <QObject>
#include <memory>

class QAction;
class QMenu;

namespace gts::ui {

class DetectionController;
class EvaluationDashboard;
class FailureBrowser;
class NavigationController;
class WindowContext;
struct EvaluationReport;

class EvaluationController : public QObject {
  Q_OBJECT
 public:
  EvaluationController(WindowContext& context, DetectionController& detection,
                       NavigationController& navigation, EvaluationDashboard* dashboard,
                       FailureBrowser* failures, QObject* parent);
  // Evaluate methods (Ctrl+Shift+E).
  void addActions(QMenu* menu);
  // Starts the evaluation job; `evaluated` or `evaluationFailed` follows.
  void evaluate();
  std::shared_ptr<const EvaluationReport> report() const { return report_; }

 Q_SIGNALS:
  void evaluated();
  void evaluationFailed(const QString& message);

 private:
  WindowContext& context_;
  DetectionController& detection_;
  NavigationController& navigation_;
  EvaluationDashboard* dashboard_;
  FailureBrowser* failures_;
  std::shared_ptr<const EvaluationReport> report_;
  QAction* evaluateAction_ = nullptr;
  quint64 request_ = 0;
};

}  // namespace gts::ui
