#include "gts/ui/hypothesis_table.h"

#include <QHeaderView>
#include <cmath>

#include "gts/detect/detector.h"
#include "gts/ui/object_palette.h"
#include "number_text.h"

namespace gts::ui {

namespace {
// A table item that sorts by a number rather than by its text.
class NumberItem : public QTableWidgetItem {
 public:
  NumberItem(const QString& text, double value) : QTableWidgetItem(text) {
    setData(Qt::UserRole, value);
    setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
  }
  bool operator<(const QTableWidgetItem& other) const override {
    return data(Qt::UserRole).toDouble() < other.data(Qt::UserRole).toDouble();
  }
};

QString statusText(HypothesisStatus s) {
  switch (s) {
    case HypothesisStatus::TruePositive:
      return "true positive";
    case HypothesisStatus::FalsePositive:
      return "false positive";
    case HypothesisStatus::Ignored:
      return "ignored (don't care)";
    case HypothesisStatus::NotDeclared:
      return "below threshold";
  }
  return {};
}
}  // namespace

HypothesisTable::HypothesisTable(QWidget* parent) : QTableWidget(parent) {
  setColumnCount(6);
  setHorizontalHeaderLabels({"#", "Object", "Score", "Status", "Error (mm)", "Detector's rule"});
  setSelectionBehavior(QAbstractItemView::SelectRows);
  setSelectionMode(QAbstractItemView::SingleSelection);
  setEditTriggers(QAbstractItemView::NoEditTriggers);
  verticalHeader()->setVisible(false);
  horizontalHeader()->setStretchLastSection(true);
  setSortingEnabled(true);
  connect(this, &QTableWidget::itemSelectionChanged, this, [this] {
    if (!updating_) Q_EMIT hypothesisSelected(selectedHypothesis());
  });
}

void HypothesisTable::setBundle(std::shared_ptr<const ViewBundle> bundle) {
  updating_ = true;
  setSortingEnabled(false);
  clearContents();
  const int n = bundle ? int(bundle->hypotheses.size()) : 0;
  setRowCount(n);
  for (int i = 0; i < n; ++i) {
    const HypothesisOverlay& h = bundle->hypotheses[i];
    auto* idx = new NumberItem(QString::number(i), i);
    auto* obj = new NumberItem(QString::number(h.objectId), h.objectId);
    obj->setData(Qt::DecorationRole, objectColor(h.objectId));
    obj->setTextAlignment(Qt::AlignLeft | Qt::AlignVCenter);
    auto* score = new NumberItem(generalText(h.score, 4), h.score);
    auto* status = new QTableWidgetItem(statusText(h.status));
    const QColor c = h.status == HypothesisStatus::TruePositive    ? truePositiveColor()
                     : h.status == HypothesisStatus::FalsePositive ? falsePositiveColor()
                                                                   : QColor(150, 150, 150);
    status->setForeground(c);
    const bool finite = std::isfinite(h.translationError);
    auto* err = new NumberItem(finite ? decimalText(h.translationError * 1000, 1) : "—",
                               finite ? h.translationError : 1e9);
    // The built-in detector's decision for the cluster (imported results have none).
    QString rule;
    if (bundle->detections && h.cluster >= 0 &&
        h.cluster < int(bundle->detections->clusters.size())) {
      const detect::RuleDecision& d = bundle->detections->clusters[std::size_t(h.cluster)].decision;
      rule = d.declared ? QString("declared") : QString("rejected: ") + detect::toString(d.rule);
    }
    auto* decision = new QTableWidgetItem(rule);
    QTableWidgetItem* items[] = {idx, obj, score, status, err, decision};
    for (int c2 = 0; c2 < 6; ++c2)
      setItem(i, c2, items[c2]);
  }
  setSortingEnabled(true);
  resizeColumnsToContents();
  updating_ = false;
}

void HypothesisTable::selectHypothesis(int index) {
  updating_ = true;
  clearSelection();
  for (int r = 0; r < rowCount(); ++r)
    if (item(r, 0) && item(r, 0)->data(Qt::UserRole).toInt() == index) {
      selectRow(r);
      scrollToItem(item(r, 0));
    }
  updating_ = false;
}

int HypothesisTable::selectedHypothesis() const {
  const auto rows = selectionModel()->selectedRows();
  if (rows.isEmpty()) return -1;
  return item(rows.front().row(), 0)->data(Qt::UserRole).toInt();
}

}  // namespace gts::ui
