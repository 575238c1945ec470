#include "gts/ui/evaluation_dashboard.h"

#include <QComboBox>
#include <QGraphicsLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QSplitter>
#include <QTabWidget>
#include <QTableWidget>
#include <QVBoxLayout>
#include <QtCharts/QBarCategoryAxis>
#include <QtCharts/QBarSeries>
#include <QtCharts/QBarSet>
#include <QtCharts/QChart>
#include <QtCharts/QChartView>
#include <QtCharts/QLineSeries>
#include <QtCharts/QValueAxis>
#include <algorithm>
#include <map>

#include "gts/ui/evaluation_report.h"
#include "number_text.h"

using namespace QtCharts;

namespace gts::ui {

namespace {

QChartView* makeChartView(QWidget* parent, const QString& name) {
  auto* view = new QChartView(new QChart, parent);
  view->setObjectName(name);
  view->setRenderHint(QPainter::Antialiasing);
  // A dock is short: the legend beside the plot, no margins beyond the axes' own.
  QChart* chart = view->chart();
  chart->legend()->setAlignment(Qt::AlignRight);
  chart->setMargins(QMargins(2, 2, 2, 2));
  chart->layout()->setContentsMargins(0, 0, 0, 0);
  chart->setBackgroundRoundness(0);
  view->setMinimumHeight(160);
  return view;
}

// Replaces a chart's series and axes.
QChart* freshChart(QChartView* view, const QString& title) {
  QChart* chart = view->chart();
  chart->removeAllSeries();
  for (QAbstractAxis* a : chart->axes()) {
    chart->removeAxis(a);
    delete a;
  }
  chart->setTitle(title);
  return chart;
}

template <typename Row>
QString methodText(const Row& r) {
  return QString::fromStdString(methodName(r));
}

QTableWidgetItem* cell(const QString& text) {
  auto* item = new QTableWidgetItem(text);
  item->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
  return item;
}

}  // namespace

EvaluationDashboard::EvaluationDashboard(QWidget* parent) : QWidget(parent) {
  setObjectName("EvaluationDashboard");
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(4, 4, 4, 4);
  auto* top = new QHBoxLayout;
  note_ = new QLabel(this);
  note_->setObjectName("EvaluationNote");
  note_->setWordWrap(true);
  labels_ = new QComboBox(this);
  labels_->setObjectName("EvaluationLabels");
  labels_->addItems({"Willow", "Willow-Vis", "Willow-20"});
  labels_->setToolTip("The label set the charts show");
  top->addWidget(note_, 1);
  top->addWidget(labels_);
  layout->addLayout(top);
  tabs_ = new QTabWidget(this);
  tabs_->setObjectName("EvaluationTabs");
  methods_ = new QTableWidget(0, 7, this);
  methods_->setObjectName("MethodTable");
  methods_->setHorizontalHeaderLabels(
      {"Method", "Precision", "Recall", "F-score", "TP", "FP", "FN"});
  perScene_ = makeChartView(this, "SceneChart");
  curve_ = makeChartView(this, "CurveChart");
  confusion_ = new QTableWidget(this);
  confusion_->setObjectName("ConfusionTable");
  auto* posePage = new QSplitter(Qt::Horizontal, this);
  poses_ = new QTableWidget(0, 12, posePage);
  poses_->setObjectName("PoseTable");
  poses_->setHorizontalHeaderLabels({"Method", "TP", "t mm", "R deg", "ADD mm", "ADD-S mm",
                                     "MSSD mm", "MSPD px", "VSD 20 mm", "AR", "AR VSD/MSSD/MSPD",
                                     "ADD / ADD-S < 0.1 d"});
  poseChart_ = makeChartView(posePage, "PoseChart");
  posePage->addWidget(poses_);
  posePage->addWidget(poseChart_);
  posePage->setStretchFactor(1, 1);
  posePage->setSizes({620, 700});
  visibility_ = makeChartView(this, "VisibilityChart");
  for (QTableWidget* t : {methods_, poses_, confusion_}) {
    t->setEditTriggers(QAbstractItemView::NoEditTriggers);
    t->verticalHeader()->hide();
  }
  confusion_->verticalHeader()->show();
  methods_->horizontalHeader()->setSectionResizeMode(0, QHeaderView::Stretch);
  tabs_->addTab(methods_, "Methods");
  tabs_->addTab(perScene_, "Per scene");
  tabs_->addTab(curve_, "Precision-recall");
  tabs_->addTab(confusion_, "Confusion");
  tabs_->addTab(posePage, "Poses");
  tabs_->addTab(visibility_, "Visibility");
  layout->addWidget(tabs_, 1);
  connect(labels_, qOverload<int>(&QComboBox::currentIndexChanged), this, [this] { refill(); });
  clear("Evaluate (Evaluation menu) to compare the methods on the loaded run.");
}

void EvaluationDashboard::clear(const QString& message) {
  report_.reset();
  note_->setText(message);
  refill();
}

void EvaluationDashboard::setReport(std::shared_ptr<const EvaluationReport> report) {
  report_ = std::move(report);
  note_->setText(report_->methods.empty()
                     ? report_->methodsNote
                     : "Thresholds chosen per scene by leave-one-out: each scene is scored with "
                       "the setting that has the highest F on all the other scenes.");
  refill();
}

void EvaluationDashboard::setLabelSet(LabelSet labels) {
  labels_->setCurrentIndex(int(labels));
}

void EvaluationDashboard::refill() {
  fillMethods();
  fillPerScene();
  fillCurve();
  fillConfusion();
  fillPoses();
  fillVisibility();
}

void EvaluationDashboard::fillMethods() {
  methods_->setRowCount(0);
  if (!report_) return;
  // Table IX's order: label set, then method.
  std::vector<const MethodLabelResult*> rows;
  for (int l = 0; l < kLabelSets; ++l)
    for (const MethodLabelResult& r : report_->methods)
      if (int(r.labels) == l) rows.push_back(&r);
  methods_->setRowCount(int(rows.size()));
  for (int i = 0; i < int(rows.size()); ++i) {
    const MethodLabelResult& r = *rows[std::size_t(i)];
    methods_->setItem(
        i, 0,
        new QTableWidgetItem(
            QString("%1 [%2]").arg(QString::fromLatin1(paperName(r.labels))).arg(methodText(r))));
    methods_->setItem(i, 1, cell(decimalText(r.total.precision(), 4)));
    methods_->setItem(i, 2, cell(decimalText(r.total.recall(), 4)));
    methods_->setItem(i, 3, cell(decimalText(r.total.f1(), 4)));
    methods_->setItem(i, 4, cell(QString::number(r.total.truePositives)));
    methods_->setItem(i, 5, cell(QString::number(r.total.falsePositives)));
    methods_->setItem(i, 6, cell(QString::number(r.total.falseNegatives)));
  }
}

void EvaluationDashboard::fillPerScene() {
  QChart* chart = freshChart(perScene_, "F-score per scene (" + labels_->currentText() + ")");
  if (!report_ || report_->methods.empty()) return;
  auto* series = new QBarSeries;
  QStringList scenes;
  for (const MethodLabelResult& r : report_->methods) {
    if (int(r.labels) != labels_->currentIndex()) continue;
    auto* set = new QBarSet(methodText(r));
    if (scenes.isEmpty())
      for (const SceneChoice& s : r.scenes)
        scenes << QString::number(s.sceneId);
    for (const SceneChoice& s : r.scenes)
      *set << s.counts.f1();
    series->append(set);
  }
  chart->addSeries(series);
  auto* x = new QBarCategoryAxis;
  x->append(scenes);
  x->setTitleText("scene");
  auto* y = new QValueAxis;
  y->setRange(0, 1);
  y->setTitleText("F");
  chart->addAxis(x, Qt::AlignBottom);
  chart->addAxis(y, Qt::AlignLeft);
  series->attachAxis(x);
  series->attachAxis(y);
}

void EvaluationDashboard::fillCurve() {
  QChart* chart =
      freshChart(curve_, "Precision against recall over each method's threshold (" +
                             labels_->currentText() + "; blending: the blended-score threshold)");
  if (!report_ || report_->methods.empty()) return;
  auto* x = new QValueAxis;
  x->setRange(0, 1);
  x->setTitleText("recall");
  auto* y = new QValueAxis;
  y->setRange(0, 1);
  y->setTitleText("precision");
  chart->addAxis(x, Qt::AlignBottom);
  chart->addAxis(y, Qt::AlignLeft);
  for (const MethodLabelResult& r : report_->methods) {
    if (int(r.labels) != labels_->currentIndex()) continue;
    auto* line = new QLineSeries;
    line->setName(methodText(r));
    line->setPointsVisible(true);
    for (const CurvePoint& p : r.curve)
      line->append(p.counts.recall(), p.counts.precision());
    chart->addSeries(line);
    line->attachAxis(x);
    line->attachAxis(y);
  }
}

void EvaluationDashboard::fillConfusion() {
  confusion_->clear();
  confusion_->setRowCount(0);
  confusion_->setColumnCount(0);
  if (!report_) return;
  const ConfusionMatrix& c = report_->confusion[std::size_t(labels_->currentIndex())];
  const int n = int(c.objects.size());
  if (n == 0) return;
  confusion_->setRowCount(n + 1);
  confusion_->setColumnCount(n + 1);
  QStringList rows, columns;
  for (int id : c.objects) {
    rows << QString("declared %1").arg(id);
    columns << QString::number(id);
  }
  rows << "missed";
  columns << "none / pose off";
  confusion_->setVerticalHeaderLabels(rows);
  confusion_->setHorizontalHeaderLabels(columns);
  int top = 1;
  for (const auto& row : c.counts)
    for (int v : row)
      top = std::max(top, v);
  for (int r = 0; r <= n; ++r)
    for (int k = 0; k <= n; ++k) {
      const int v = c.counts[std::size_t(r)][std::size_t(k)];
      auto* item = cell(v ? QString::number(v) : QString());
      if (v) {
        // Right on the diagonal in green, confusions and misses in red, darker for more.
        const int shade = 255 - int(170.0 * v / top);
        item->setBackground(r == k && r < n ? QColor(shade, 255, shade)
                                            : QColor(255, shade, shade));
      }
      item->setToolTip(QString("%1, true %2: %3").arg(rows[r]).arg(columns[k]).arg(v));
      confusion_->setItem(r, k, item);
    }
  confusion_->resizeColumnsToContents();
}

void EvaluationDashboard::fillPoses() {
  poses_->setRowCount(0);
  QChart* chart = freshChart(poseChart_, "Translation error of the true positives (Willow labels)");
  if (!report_ || report_->poses.empty()) return;
  poses_->setRowCount(int(report_->poses.size()));
  constexpr int kBins = 10;
  constexpr double kBinMm = 2.0;
  auto* series = new QBarSeries;
  for (int i = 0; i < int(report_->poses.size()); ++i) {
    const MethodPoseAccuracy& p = report_->poses[std::size_t(i)];
    auto medianOf = [&](double PoseErrors::*field) {
      std::vector<double> v;
      for (const TruePositivePose& t : p.accuracy.truePositives)
        v.push_back(t.errors.*field);
      return median(std::move(v));
    };
    poses_->setItem(i, 0, new QTableWidgetItem(methodText(p)));
    poses_->setItem(i, 1, cell(QString::number(p.accuracy.truePositives.size())));
    poses_->setItem(i, 2, cell(decimalText(1e3 * medianOf(&PoseErrors::translation), 1)));
    poses_->setItem(i, 3, cell(decimalText(medianOf(&PoseErrors::rotationDeg), 1)));
    poses_->setItem(i, 4, cell(decimalText(1e3 * medianOf(&PoseErrors::add), 1)));
    poses_->setItem(i, 5, cell(decimalText(1e3 * medianOf(&PoseErrors::adds), 1)));
    poses_->setItem(i, 6, cell(decimalText(1e3 * medianOf(&PoseErrors::mssd), 1)));
    poses_->setItem(i, 7, cell(decimalText(medianOf(&PoseErrors::mspd), 1)));
    poses_->setItem(i, 8, cell(decimalText(medianOf(&PoseErrors::vsd20), 3)));
    poses_->setItem(i, 9, cell(decimalText(p.accuracy.ar, 3)));
    poses_->setItem(i, 10,
                    cell(QString("%1 / %2 / %3")
                             .arg(decimalText(p.accuracy.arVsd, 3))
                             .arg(decimalText(p.accuracy.arMssd, 3))
                             .arg(decimalText(p.accuracy.arMspd, 3))));
    poses_->setItem(i, 11,
                    cell(QString("%1 / %2")
                             .arg(decimalText(p.accuracy.addRecall, 3))
                             .arg(decimalText(p.accuracy.addsRecall, 3))));
    std::vector<int> counts(kBins, 0);
    for (const TruePositivePose& t : p.accuracy.truePositives)
      ++counts[std::size_t(std::min(kBins - 1, int(1e3 * t.errors.translation / kBinMm)))];
    auto* set = new QBarSet(methodText(p));
    for (int c : counts)
      *set << c;
    series->append(set);
  }
  poses_->resizeColumnsToContents();
  chart->addSeries(series);
  auto* x = new QBarCategoryAxis;
  for (int b = 0; b < kBins; ++b)
    x->append(b + 1 < kBins ? QString::number((b + 1) * kBinMm) : QString(">%1").arg(b * kBinMm));
  x->setTitleText("translation error up to, mm");
  auto* y = new QValueAxis;
  y->setTitleText("true positives");
  y->setLabelFormat("%d");
  chart->addAxis(x, Qt::AlignBottom);
  chart->addAxis(y, Qt::AlignLeft);
  series->attachAxis(x);
  series->attachAxis(y);
  y->applyNiceNumbers();
}

void EvaluationDashboard::fillVisibility() {
  QChart* chart = freshChart(visibility_, "Visible fraction of the instances found and missed (" +
                                              labels_->currentText() + ", loaded results)");
  if (!report_) return;
  const VisibilityHistogram& h = report_->visibility[std::size_t(labels_->currentIndex())];
  if (h.detected.empty()) return;
  auto* found = new QBarSet("detected");
  auto* missed = new QBarSet("missed");
  found->setColor(QColor(60, 170, 80));
  missed->setColor(QColor(210, 70, 60));
  QStringList bins;
  const int n = int(h.detected.size());
  int top = 1;
  for (int b = 0; b < n; ++b) {
    *found << h.detected[std::size_t(b)];
    *missed << h.missed[std::size_t(b)];
    top = std::max({top, h.detected[std::size_t(b)], h.missed[std::size_t(b)]});
    bins << QString("%1").arg(100 * (b + 1) / n);
  }
  auto* series = new QBarSeries;
  series->append(found);
  series->append(missed);
  chart->addSeries(series);
  auto* x = new QBarCategoryAxis;
  x->append(bins);
  x->setTitleText("visible fraction up to, %");
  auto* y = new QValueAxis;
  y->setRange(0, top);
  y->setTitleText("instances");
  y->setLabelFormat("%d");
  y->applyNiceNumbers();
  chart->addAxis(x, Qt::AlignBottom);
  chart->addAxis(y, Qt::AlignLeft);
  series->attachAxis(x);
  series->attachAxis(y);
}

}  // namespace gts::ui
