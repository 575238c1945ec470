#include "gts/ui/failure_browser.h"

#include <QComboBox>
#include <QDoubleSpinBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QSignalBlocker>
#include <QTableWidget>
#include <QVBoxLayout>
#include <cmath>
#include <set>

#include "gts/ui/evaluation_report.h"
#include "number_text.h"

namespace gts::ui {

namespace {
constexpr int kThumbWidth = 96, kThumbHeight = 72;
enum Column { kThumb, kKind, kObject, kScene, kView, kVisible, kScore, kWhy, kColumns };
}  // namespace

FailureBrowser::FailureBrowser(QWidget* parent) : QWidget(parent) {
  setObjectName("FailureBrowser");
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(4, 4, 4, 4);
  auto* filters = new QHBoxLayout;
  labels_ = new QComboBox(this);
  labels_->setObjectName("FailureLabels");
  labels_->addItems({"Willow", "Willow-Vis", "Willow-20"});
  kind_ = new QComboBox(this);
  kind_->setObjectName("FailureKind");
  kind_->addItem("FP and FN", -1);
  kind_->addItem("False positives", int(Failure::Kind::FalsePositive));
  kind_->addItem("False negatives", int(Failure::Kind::FalseNegative));
  object_ = new QComboBox(this);
  object_->setObjectName("FailureObject");
  scene_ = new QComboBox(this);
  scene_->setObjectName("FailureScene");
  from_ = new QDoubleSpinBox(this);
  to_ = new QDoubleSpinBox(this);
  for (QDoubleSpinBox* b : {from_, to_}) {
    b->setRange(0, 100);
    b->setSuffix(" %");
    b->setDecimals(0);
    b->setToolTip("Visible fraction of the instance (failures without one are always listed)");
  }
  to_->setValue(100);
  filters->addWidget(labels_);
  filters->addWidget(kind_);
  filters->addWidget(object_, 1);
  filters->addWidget(scene_);
  filters->addWidget(new QLabel("visible", this));
  filters->addWidget(from_);
  filters->addWidget(new QLabel("to", this));
  filters->addWidget(to_);
  layout->addLayout(filters);
  summary_ = new QLabel(this);
  summary_->setObjectName("FailureSummary");
  summary_->setWordWrap(true);
  layout->addWidget(summary_);
  table_ = new QTableWidget(0, kColumns, this);
  table_->setObjectName("FailureTable");
  table_->setHorizontalHeaderLabels(
      {"", "Kind", "Object", "Scene", "View", "Visible", "Score", "Why"});
  table_->setSelectionBehavior(QAbstractItemView::SelectRows);
  table_->setSelectionMode(QAbstractItemView::SingleSelection);
  table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  table_->setIconSize(QSize(kThumbWidth, kThumbHeight));
  table_->verticalHeader()->setDefaultSectionSize(kThumbHeight + 4);
  table_->verticalHeader()->hide();
  table_->horizontalHeader()->setStretchLastSection(true);
  table_->setColumnWidth(kThumb, kThumbWidth + 8);
  layout->addWidget(table_, 1);

  for (QComboBox* c : {labels_, kind_, object_, scene_})
    connect(c, qOverload<int>(&QComboBox::currentIndexChanged), this, [this] { refill(); });
  for (QDoubleSpinBox* b : {from_, to_})
    connect(b, qOverload<double>(&QDoubleSpinBox::valueChanged), this, [this] { refill(); });
  connect(table_, &QTableWidget::currentCellChanged, this, [this](int row) {
    if (row >= 0 && row < rows()) Q_EMIT failureSelected(failureAt(row));
  });
  clear("Evaluate (Evaluation menu) to list the failures of the loaded results.");
}

void FailureBrowser::clear(const QString& message) {
  report_.reset();
  shown_.clear();
  table_->setRowCount(0);
  summary_->setText(message);
}

void FailureBrowser::setReport(std::shared_ptr<const EvaluationReport> report) {
  report_ = std::move(report);
  const QSignalBlocker a(object_), b(scene_);
  object_->clear();
  object_->addItem("All objects", 0);
  std::set<int> objects, scenes;
  for (const auto& list : report_->failures)
    for (const Failure& f : list) {
      objects.insert(f.objectId);
      scenes.insert(f.sceneId);
    }
  for (int id : objects) {
    const auto name = report_->objectNames.find(id);
    object_->addItem(
        QString("%1 %2").arg(id).arg(name != report_->objectNames.end() ? name->second : QString()),
        id);
  }
  scene_->clear();
  scene_->addItem("All scenes", -1);
  for (int id : scenes)
    scene_->addItem(QString("Scene %1").arg(id), id);
  refill();
}

void FailureBrowser::setLabelSet(LabelSet labels) {
  labels_->setCurrentIndex(int(labels));
}
void FailureBrowser::setKind(int kind) {
  kind_->setCurrentIndex(kind_->findData(kind));
}
void FailureBrowser::setObject(int objectId) {
  object_->setCurrentIndex(std::max(0, object_->findData(objectId)));
}
void FailureBrowser::setScene(int sceneId) {
  scene_->setCurrentIndex(std::max(0, scene_->findData(sceneId)));
}
void FailureBrowser::setVisibleRange(double from, double to) {
  from_->setValue(100 * from);
  to_->setValue(100 * to);
}

void FailureBrowser::selectRow(int row) {
  table_->setCurrentCell(row, kKind);
}

void FailureBrowser::refill() {
  shown_.clear();
  table_->setRowCount(0);
  if (!report_) return;
  const auto& list = report_->failures[std::size_t(std::max(0, labels_->currentIndex()))];
  const int kind = kind_->currentData().toInt();
  const int object = object_->currentData().toInt();
  const int scene = scene_->currentData().toInt();
  const double from = from_->value() / 100.0, to = to_->value() / 100.0;
  int fp = 0, fn = 0;
  for (const Failure& f : list) {
    if (kind >= 0 && int(f.kind) != kind) continue;
    if (object > 0 && f.objectId != object) continue;
    if (scene >= 0 && f.sceneId != scene) continue;
    if (std::isfinite(f.visibleFraction) &&
        (f.visibleFraction < from - 1e-9 || f.visibleFraction > to + 1e-9))
      continue;
    shown_.push_back(&f);
    ++(f.kind == Failure::Kind::FalsePositive ? fp : fn);
  }
  summary_->setText(QString("%1 false positives and %2 false negatives shown, of %3 failures "
                            "under the %4 labels. Select one to show it in its view.")
                        .arg(fp)
                        .arg(fn)
                        .arg(list.size())
                        .arg(labels_->currentText()));
  table_->setRowCount(int(shown_.size()));
  for (int r = 0; r < int(shown_.size()); ++r) {
    const Failure& f = *shown_[std::size_t(r)];
    auto* thumb = new QTableWidgetItem;
    const auto t = report_->thumbnails.find(EvaluationReport::keyOf(f));
    if (t != report_->thumbnails.end()) thumb->setIcon(QIcon(QPixmap::fromImage(t->second)));
    table_->setItem(r, kThumb, thumb);
    const bool falsePositive = f.kind == Failure::Kind::FalsePositive;
    table_->setItem(r, kKind, new QTableWidgetItem(falsePositive ? "FP" : "FN"));
    const auto name = report_->objectNames.find(f.objectId);
    table_->setItem(r, kObject,
                    new QTableWidgetItem(
                        QString("%1 %2")
                            .arg(f.objectId)
                            .arg(name != report_->objectNames.end() ? name->second : QString())));
    table_->setItem(r, kScene, new QTableWidgetItem(QString::number(f.sceneId)));
    table_->setItem(r, kView, new QTableWidgetItem(QString::number(f.viewId)));
    table_->setItem(
        r, kVisible,
        new QTableWidgetItem(std::isfinite(f.visibleFraction) ? percentText(f.visibleFraction, 0)
                                                              : QString("-")));
    table_->setItem(
        r, kScore,
        new QTableWidgetItem(std::isfinite(f.score) ? generalText(f.score, 4) : QString("-")));
    table_->setItem(r, kWhy, new QTableWidgetItem(QString::fromStdString(f.why)));
  }
}

}  // namespace gts::ui
