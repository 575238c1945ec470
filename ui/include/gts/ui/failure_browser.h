#pragma once
// The failure browser: every false positive and false negative of the loaded results as a row
// with a thumbnail crop of its view, filterable by label set, kind, object, scene and visible
// fraction. Selecting a row asks for its view to be shown with the failure selected.
#include <QWidget>
#include <memory>
#include <vector>

#include "gts/eval/failures.h"
#include "gts/eval/matching.h"

class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QTableWidget;

namespace gts::ui {

struct EvaluationReport;

class FailureBrowser : public QWidget {
  Q_OBJECT
 public:
  explicit FailureBrowser(QWidget* parent = nullptr);
  // Tall enough for a chart or a few thumbnails when its dock first opens.
  QSize sizeHint() const override { return {900, 420}; }
  void setReport(std::shared_ptr<const EvaluationReport> report);
  void clear(const QString& message);

  // Filters (the widgets' own, settable for tests). kind: -1 all, else Failure::Kind.
  void setLabelSet(LabelSet labels);
  void setKind(int kind);
  void setObject(int objectId);  // 0: all
  void setScene(int sceneId);    // -1: all
  void setVisibleRange(double from, double to);

  int rows() const { return int(shown_.size()); }
  const Failure& failureAt(int row) const { return *shown_[std::size_t(row)]; }
  void selectRow(int row);
  QTableWidget* table() const { return table_; }

 Q_SIGNALS:
  void failureSelected(const gts::Failure& failure);

 private:
  void refill();

  std::shared_ptr<const EvaluationReport> report_;
  std::vector<const Failure*> shown_;
  QLabel* summary_;
  QComboBox *labels_, *kind_, *object_, *scene_;
  QDoubleSpinBox *from_, *to_;
  QTableWidget* table_;
};

}  // namespace gts::ui
