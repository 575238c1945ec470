#include "gts/ui/score_panel.h"

#include <QHeaderView>
#include <QLabel>
#include <QPushButton>
#include <QTableWidget>
#include <QVBoxLayout>

namespace gts::ui {

ScorePanel::ScorePanel(QWidget* parent) : QWidget(parent) {
  setObjectName("ScorePanel");
  auto* layout = new QVBoxLayout(this);
  table_ = new QTableWidget(kRows, ColumnCount, this);
  table_->setObjectName("ScoreTable");
  table_->setHorizontalHeaderLabels({"TP", "FP", "FN", "ignored", "precision", "recall", "F"});
  table_->setVerticalHeaderLabels({"Willow (original)", "Willow-Vis", "Willow-20"});
  table_->verticalHeaderItem(0)->setToolTip("Every labelled instance counts");
  table_->verticalHeaderItem(1)->setToolTip(
      "Fully occluded instances are not present: detecting one is a false positive");
  table_->verticalHeaderItem(2)->setToolTip(
      "Instances below 20 % visible are don't-care: detecting one is neither a true nor a false "
      "positive (Table IX)");
  table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  table_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  table_->verticalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  table_->horizontalHeader()->setStretchLastSection(true);
  // Three rows: no empty table area below them.
  table_->setSizeAdjustPolicy(QAbstractScrollArea::AdjustToContents);
  table_->setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Maximum);
  for (int r = 0; r < kRows; ++r)
    for (int c = 0; c < ColumnCount; ++c) {
      auto* item = new QTableWidgetItem("—");
      item->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
      table_->setItem(r, c, item);
    }
  summary_ = new QLabel("Import detection results to score them.", this);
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
    const QString values[] = {
        QString::number(c.truePositives),       QString::number(c.falsePositives),
        QString::number(c.falseNegatives),      QString::number(c.ignored),
        QString::number(c.precision(), 'f', 4), QString::number(c.recall(), 'f', 4),
        QString::number(c.f1(), 'f', 4)};
    for (int col = 0; col < ColumnCount; ++col)
      table_->item(r, col)->setText(values[col]);
  }
  summary_->setText(summary);
}

void ScorePanel::clearScores(const QString& why) {
  hasScores_ = false;
  totals_ = {};
  for (int r = 0; r < kRows; ++r)
    for (int c = 0; c < ColumnCount; ++c)
      table_->item(r, c)->setText("—");
  summary_->setText(why);
}

void ScorePanel::setPending() {
  summary_->setText("Scoring…");
}

QString ScorePanel::cell(int row, int column) const {
  return table_->item(row, column)->text();
}
QString ScorePanel::summary() const {
  return summary_->text();
}

}  // namespace gts::ui
