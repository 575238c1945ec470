#pragma once
// The Hypotheses dock: the current view's hypotheses with object, score, match status and the
// distance to the nearest instance of the object, coloured by status; the detector's rule and,
// for a view the global verification decided, whether it kept each one. Its summary line (placed
// above it by the window) gives the verification's solution: reward, iterations, time.
#include <QLabel>
#include <QTableWidget>
#include <memory>

#include "gts/ui/view_bundle.h"

namespace gts::ui {

class HypothesisTable : public QTableWidget {
  Q_OBJECT
 public:
  explicit HypothesisTable(QWidget* parent = nullptr);
  void setBundle(std::shared_ptr<const ViewBundle> bundle);
  void selectHypothesis(int index);  // without emitting
  int selectedHypothesis() const;
  // "Global verification: reward 5210 · 300 iterations, 412 solutions · 0.03 s · physics";
  // hidden for a view without one. Not a child of the table: the window places it.
  QLabel* verificationSummary() const { return summary_; }

 Q_SIGNALS:
  void hypothesisSelected(int index);

 private:
  bool updating_ = false;
  QLabel* summary_ = nullptr;
};

}  // namespace gts::ui
