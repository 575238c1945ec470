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

// What the global verification did with a cluster's hypothesis; empty when it did not run there.
QString verificationText(const detect::ViewDetections& d, int cluster) {
  const detect::ViewVerification& v = d.verification;
  if (!v.ran || cluster < 0 || cluster >= int(v.solution.size())) return {};
  if (v.solution[std::size_t(cluster)] >= 0) return "kept";
  const detect::RuleDecision& dec = d.clusters[std::size_t(cluster)].decision;
  return dec.rule == detect::Rule::VerificationLeftOut ? "left out" : "not verified";
}

// Beside the score, where a narrow dock still shows it.
constexpr int kVerificationColumn = 3;

QString summaryText(const detect::ViewVerification& v) {
  // Non-breaking spaces keep each figure with its unit when the dock wraps the line.
  QString s = QString::fromUtf8(
                  "Global verification: reward %1 · %2\u00a0iterations, %3\u00a0solutions · "
                  "%4\u00a0s")
                  .arg(generalText(v.reward, 6))
                  .arg(v.iterations)
                  .arg(v.evaluations)
                  .arg(decimalText(v.seconds, 2));
  if (v.physics) s += QString::fromUtf8(" · physics (%1\u00a0simulations)").arg(v.simulations);
  return s;
}
}  // namespace

HypothesisTable::HypothesisTable(QWidget* parent) : QTableWidget(parent) {
  summary_ = new QLabel;
  summary_->setObjectName("VerificationSummary");
  summary_->setWordWrap(true);
  summary_->hide();
  setColumnCount(7);
  setHorizontalHeaderLabels(
      {"#", "Object", "Score", "Verification", "Status", "Error (mm)", "Detector's rule"});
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
    const QString verdict =
        bundle->detections ? verificationText(*bundle->detections, h.cluster) : QString();
    auto* verified = new QTableWidgetItem(verdict);
    if (verdict == "kept") {
      verified->setForeground(truePositiveColor());
      verified->setToolTip("In the solution that best explains the view's depth");
    } else if (verdict == "left out") {
      verified->setForeground(falsePositiveColor());
      verified->setToolTip("The view's depth is explained better without it");
    } else if (!verdict.isEmpty()) {
      verified->setToolTip(
          "No candidate of its cluster passed the colour check with a mesh to render: the "
          "rules decided it");
    }
    QTableWidgetItem* items[] = {idx, obj, score, verified, status, err, decision};
    for (int c2 = 0; c2 < 7; ++c2)
      setItem(i, c2, items[c2]);
  }
  const bool verifiedView = bundle && bundle->detections && bundle->detections->verification.ran;
  setColumnHidden(kVerificationColumn, !verifiedView);
  summary_->setVisible(verifiedView);
  summary_->setText(verifiedView ? summaryText(bundle->detections->verification) : QString());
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
