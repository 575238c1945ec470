#pragma once
// The Scores dock: precision, recall and F of the loaded hypotheses against the corrected
// ground truth under the paper's three label sets side by side (Willow / Willow-Vis /
// Willow-20, Table IX), with TP / FP / FN / ignored counts, so the user sees how a detector's
// numbers move as the labels are corrected. The window recomputes it after every edit.
#include <QWidget>
#include <array>

#include "gts/eval/counts.h"
#include "gts/eval/matching.h"

class QLabel;
class QPushButton;
class QTableWidget;

namespace gts::ui {

class ScorePanel : public QWidget {
  Q_OBJECT
 public:
  enum Column { TP, FP, FN, Ignored, Precision, Recall, F, ColumnCount };
  static constexpr int kRows = 3;  // Original, Vis, Twenty

  explicit ScorePanel(QWidget* parent = nullptr);
  // The totals of one evaluation per label set (Original, Vis, Twenty) and a line on what was
  // scored.
  void setScores(const std::array<Counts, kRows>& totals, const QString& summary);
  // Nothing to score (no hypotheses loaded) or a failure: the table is cleared.
  void clearScores(const QString& why);
  // "Scoring…" while a recomputation runs.
  void setPending();
  // The figure `column` (a Column) of label set `row` (0 Original, 1 Vis, 2 Twenty).
  QString cell(int row, int column) const;
  QString summary() const;
  const std::array<Counts, kRows>& totals() const { return totals_; }
  bool hasScores() const { return hasScores_; }

 Q_SIGNALS:
  void rescoreRequested();

 private:
  QTableWidget* table_;
  QLabel* summary_;
  QPushButton* rescore_;
  std::array<Counts, kRows> totals_{};
  bool hasScores_ = false;
};

}  // namespace gts::ui
