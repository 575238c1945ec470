// Main window: the layout - the docks, the status bar, and the two views side by side, stacked
// or as tabs.
#include <QDockWidget>
#include <QEvent>
#include <QHeaderView>
#include <QLabel>
#include <QSplitter>
#include <QStatusBar>
#include <QTabWidget>
#include <QTreeWidget>
#include <QVBoxLayout>

#include "gts/ui/cloud_view.h"
#include "gts/ui/detection_breakdown.h"
#include "gts/ui/evaluation_dashboard.h"
#include "gts/ui/failure_browser.h"
#include "gts/ui/hypothesis_table.h"
#include "gts/ui/image_view.h"
#include "gts/ui/instance_table.h"
#include "gts/ui/jobs_bar.h"
#include "gts/ui/main_window.h"
#include "gts/ui/properties_panel.h"
#include "gts/ui/score_panel.h"
#include "gts/ui/split_layout.h"
#include "gts/ui/view_bundle.h"

namespace gts::ui {

bool MainWindow::eventFilter(QObject* watched, QEvent* event) {
  if (watched == splitter_ && event->type() == QEvent::Resize) adaptSplit();
  return QMainWindow::eventFilter(watched, event);
}

Qt::Orientation MainWindow::splitOrientation() const {
  return splitter_->orientation();
}

void MainWindow::adaptSplit() {
  const QSize image = bundle_ && bundle_->view && !bundle_->view->color.empty()
                          ? QSize(bundle_->view->color.cols, bundle_->view->color.rows)
                          : QSize(640, 480);
  const Qt::Orientation best = bestSplit(splitter_->size(), image);
  if (best == splitter_->orientation()) return;
  splitter_->setOrientation(best);
  const int half = (best == Qt::Horizontal ? splitter_->width() : splitter_->height()) / 2;
  splitter_->setSizes({half, half});
}

void MainWindow::buildDocks() {
  auto makeDock = [this](const QString& title, const QString& name, QWidget* content,
                         Qt::DockWidgetArea area) {
    auto* dock = new QDockWidget(title, this);
    dock->setObjectName(name);  // saveState() needs names to remember the layout
    dock->setWidget(content);
    addDockWidget(area, dock);
    return dock;
  };
  browser_ = new QTreeWidget(this);
  browser_->setObjectName("DatasetBrowser");
  browser_->setHeaderLabels({"Scene / view", "Views", "Instances", "Review", "Detected"});
  browser_->header()->setStretchLastSection(false);
  browser_->header()->setSectionResizeMode(QHeaderView::ResizeToContents);
  browser_->header()->setSectionResizeMode(0, QHeaderView::Stretch);
  browser_->setMinimumWidth(300);
  browser_->setUniformRowHeights(true);
  makeDock("Dataset", "DatasetDock", browser_, Qt::LeftDockWidgetArea);

  instances_ = new InstanceTable(this);
  instances_->setObjectName("InstanceTable");
  makeDock("Instances", "InstancesDock", instances_, Qt::LeftDockWidgetArea);

  properties_ = new PropertiesPanel(this);
  makeDock("Properties", "PropertiesDock", properties_, Qt::RightDockWidgetArea);

  hypothesisTable_ = new HypothesisTable(this);
  hypothesisTable_->setObjectName("HypothesisTable");
  breakdown_ = new DetectionBreakdown(this);
  breakdown_->setObjectName("DetectionBreakdown");
  auto* hypothesesSplit = new QSplitter(Qt::Vertical, this);
  auto* hypothesesTop = new QWidget(this);
  auto* hypothesesColumn = new QVBoxLayout(hypothesesTop);
  hypothesesColumn->setContentsMargins(0, 0, 0, 0);
  hypothesesColumn->addWidget(hypothesisTable_->verificationSummary());
  hypothesesColumn->addWidget(hypothesisTable_);
  hypothesesSplit->addWidget(hypothesesTop);
  hypothesesSplit->addWidget(breakdown_);
  makeDock("Hypotheses", "HypothesesDock", hypothesesSplit, Qt::RightDockWidgetArea);
  scores_ = new ScorePanel(this);
  makeDock("Scores", "ScoresDock", scores_, Qt::RightDockWidgetArea);
  // The evaluation's docks start hidden, tabbed at the bottom: Evaluation -> Evaluate shows them.
  dashboard_ = new EvaluationDashboard(this);
  QDockWidget* evaluation =
      makeDock("Evaluation", "EvaluationDock", dashboard_, Qt::BottomDockWidgetArea);
  failureBrowser_ = new FailureBrowser(this);
  QDockWidget* failures =
      makeDock("Failures", "FailuresDock", failureBrowser_, Qt::BottomDockWidgetArea);
  tabifyDockWidget(evaluation, failures);
  evaluation->hide();
  failures->hide();
}

void MainWindow::buildStatusBar() {
  statusLabel_ = new QLabel("No dataset", this);
  statusLabel_->setObjectName("StatusLabel");
  statusBar()->addWidget(statusLabel_, 1);
  // A passing message replaces the view's line while it shows. QStatusBar hides its normal
  // widgets for a message only if they are visible at that moment, and the jobs bar appearing
  // can show the label again under the message: the two were drawn over each other.
  connect(statusBar(), &QStatusBar::messageChanged, statusLabel_,
          [this](const QString& message) { statusLabel_->setVisible(message.isEmpty()); });
  cursorLabel_ = new QLabel(this);
  cursorLabel_->setObjectName("CursorLabel");
  cursorLabel_->setMinimumWidth(260);
  statusBar()->addPermanentWidget(cursorLabel_);
  jobsBar_ = new JobsBar(jobs_, this);
  statusBar()->addPermanentWidget(jobsBar_);
}

void MainWindow::setTabbedViews(bool tabbed) {
  if (tabbed == tabs_->isVisible()) return;
  // Reparenting keeps the VTK widget and its render window alive.
  if (tabbed) {
    takeCentralWidget();
    tabs_->addTab(cloudView_, "3D");
    tabs_->addTab(imageView_, "Image");
    splitter_->setParent(this);
    splitter_->setVisible(false);
    setCentralWidget(tabs_);
    tabs_->setVisible(true);
  } else {
    takeCentralWidget();
    splitter_->addWidget(cloudView_);
    splitter_->addWidget(imageView_);
    cloudView_->show();  // the tab widget hid the tab that was not current
    imageView_->show();
    tabs_->setParent(this);
    tabs_->setVisible(false);
    setCentralWidget(splitter_);
    splitter_->setVisible(true);
  }
}

}  // namespace gts::ui
