#include "gts/ui/score_panel.h"
#include "number_text.h"

#include <QHeaderView>
#include <QLabel>
#include <QPushButton>
#include <QTableWidget>
#include <QVBoxLayout>
#include <algorithm>

namespace gts::ui {

ScorePanel::ScorePanel(QWidget* parent) : QWidget(parent) {
  setObjectName("ScorePanel");
  auto* layout = new QVBoxLayout(this);
  // The label sets side by side as columns, the figures as rows: fits a dock's width.
  table_ = new QTableWidget(ColumnCount, kRows, this);
  table_->setObjectName("ScoreTable");
  table_->setVerticalHeaderLabels({"TP", "FP", "FN", "ignored", "precision", "recall", "F"});
  table_->setHorizontalHeaderLabels({"Willow", "Willow-Vis", "Willow-20"});
  table_->horizontalHeaderItem(0)->setToolTip(
      "The original labels: every labelled instance counts");
  table_->horizontalHeaderItem(1)->setToolTip(
      "Fully occluded instances are not present: detecting one is a false positive");
  table_->horizontalHeaderItem(2)->setToolTip(
      "Instances below 20 % visible are don't-care: detecting one is neither a true nor a false "
      "positive (Table IX)");
  table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  table_->horizontalHeader()->setSectionResizeMode(QHeaderView::Stretch);
  table_->setWordWrap(false);
  table_->horizontalHeader()->setStretchLastSection(true);
  // Three rows: exactly as tall as they are, no empty table area below them; as wide as the
  // dock (the columns shrink to their contents).
  table_->setVerticalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
  table_->setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
  // Rows of one text line each, so the table's height is known before it is first shown.
  const int line = table_->fontMetrics().height();
  table_->verticalHeader()->setSectionResizeMode(QHeaderView::Fixed);
  table_->verticalHeader()->setDefaultSectionSize(line + 6);
  table_->setFixedHeight(std::max(table_->horizontalHeader()->sizeHint().height(), line + 10) +
                         ColumnCount * (line + 6) + 2 * table_->frameWidth() + 4);
  for (int r = 0; r < kRows; ++r)
    for (int c = 0; c < ColumnCount; ++c) {
      auto* item = new QTableWidgetItem("—");
      item->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
      table_->setItem(c, r, item);
    }
  summary_ = new QLabel("Run the detector or import results to score them.", this);
  summary_->setWordWrap(true);
  rescore_ = new QPushButton("Re-score", this);
  rescore_->setObjectName("rescoreButton");
  connect(rescore_, &QPushButton::clicked, this, &ScorePanel::rescoreRequested);
  layout->addWidget(table_);
  layout->addWidget(summary_);
  layout->addWidget(rescore_, 0, Qt::AlignLeft);
  layout->addStretch(1);
}

void ScorePanel::setScores(const std::array<Counts, kRows>& totals, const QString& summary) {
  totals_ = totals;
  hasScores_ = true;
  for (int r = 0; r < kRows; ++r) {
    const Counts& c = totals[r];
    const QString values[] = {QString::number(c.truePositives),
                              QString::number(c.falsePositives),
                              QString::number(c.falseNegatives),
                              QString::number(c.ignored),
                              decimalText(c.precision(), 4),
                              decimalText(c.recall(), 4),
                              decimalText(c.f1(), 4)};
    for (int col = 0; col < ColumnCount; ++col)
      table_->item(col, r)->setText(values[col]);
  }
  summary_->setText(summary);
}

void ScorePanel::clearScores(const QString& why) {
  hasScores_ = false;
  totals_ = {};
  for (int r = 0; r < kRows; ++r)
    for (int c = 0; c < ColumnCount; ++c)
      table_->item(c, r)->setText("—");
  summary_->setText(why);
}

void ScorePanel::setPending() {
  summary_->setText("Scoring…");
}

QString ScorePanel::cell(int row, int column) const {
  return table_->item(column, row)->text();
}
QString ScorePanel::summary() const {
  return summary_->text();
}

}  // namespace gts::ui
