// Main window: layout, docks, status bar and the synchronised selection.
#include "gts/ui/main_window.h"

#include <QCloseEvent>
#include <QDockWidget>
#include <QFileDialog>
#include <QHeaderView>
#include <QLabel>
#include <QLockFile>
#include <QMessageBox>
#include <QPushButton>
#include <QSettings>
#include <QSplitter>
#include <QStatusBar>
#include <QTabWidget>
#include <QTimer>
#include <QTreeWidget>
#include <QUndoStack>
#include <algorithm>

#include "gts/annotate/document.h"
#include "gts/annotate/history.h"
#include "gts/dataset/dataset.h"
#include "gts/ui/align_controller.h"
#include "gts/ui/auto_label_controller.h"
#include "gts/ui/cloud_view.h"
#include "gts/ui/detection_breakdown.h"
#include "gts/ui/detection_controller.h"
#include "gts/ui/export_controller.h"
#include "gts/ui/hypothesis_table.h"
#include "gts/ui/image_view.h"
#include "gts/ui/instance_edit_controller.h"
#include "gts/ui/instance_table.h"
#include "gts/ui/job_manager.h"
#include "gts/ui/jobs_bar.h"
#include "gts/ui/properties_panel.h"
#include "gts/ui/score_controller.h"
#include "gts/ui/score_panel.h"
#include "gts/ui/split_layout.h"
#include "gts/ui/undo_adapter.h"
#include "gts/ui/view_bundle.h"
#include "number_text.h"

namespace gts::ui {

MainWindow::MainWindow(QWidget* parent) : QMainWindow(parent) {
  setWindowTitle("GT Studio");
  setObjectName("MainWindow");
  undoStack_ = new QUndoStack(this);
  // The title's "[*]" shows "*" while there are edits the project file does not hold.
  connect(undoStack_, &QUndoStack::cleanChanged, this,
          [this] { setWindowModified(hasUnsavedChanges()); });
  jobs_ = new JobManager(this);
  exports_ = new ExportController(*this, this);
  autoLabels_ = new AutoLabelController(*this, this);
  connect(autoLabels_, &AutoLabelController::datasetLabelled, this,
          &MainWindow::datasetAutoLabelled);
  connect(exports_, &ExportController::exported, this, &MainWindow::exported);
  connect(exports_, &ExportController::exportFailed, this, &MainWindow::exportFailed);

  cloudView_ = new CloudView(this);
  cloudView_->setObjectName("CloudView");
  imageView_ = new ImageView(this);
  imageView_->setObjectName("ImageView");
  splitter_ = new QSplitter(Qt::Horizontal, this);
  splitter_->addWidget(cloudView_);
  splitter_->addWidget(imageView_);
  splitter_->setStretchFactor(0, 1);
  splitter_->setStretchFactor(1, 1);
  tabs_ = new QTabWidget(this);
  tabs_->setVisible(false);
  setCentralWidget(splitter_);
  // Side by side or stacked, whichever shows the image larger (split_layout.h).
  splitter_->installEventFilter(this);

  buildDocks();
  scoring_ = new ScoreController(*this, scores_, this);
  connect(scoring_, &ScoreController::rescored, this, &MainWindow::rescored);
  align_ = new AlignController(*this, imageView_, properties_, this);
  connect(align_, &AlignController::snapped, this, &MainWindow::snapped);
  detection_ = new DetectionController(*this, this);
  connect(detection_, &DetectionController::resultsChanged, this, &MainWindow::rebuildCurrentView);
  connect(detection_, &DetectionController::scoresStale, this, &MainWindow::scheduleRescore);
  connect(detection_, &DetectionController::hypothesesImported, this,
          &MainWindow::hypothesesImported);
  connect(detection_, &DetectionController::importFailed, this, &MainWindow::importFailed);
  instanceEdits_ = new InstanceEditController(*this, imageView_, this);
  connect(instanceEdits_, &InstanceEditController::added, this,
          [this](int objectId, int instanceIndex, bool snap) {
            if (!bundle_) return;
            const InstanceKey key{bundle_->view->sceneId, bundle_->view->viewId, objectId,
                                  instanceIndex};
            selectWhenShown_ = std::make_pair(key, snap);
          });
  buildStatusBar();
  buildMenus();

  autosaveTimer_ = new QTimer(this);
  autosaveTimer_->setInterval(30000);
  connect(autosaveTimer_, &QTimer::timeout, this, &MainWindow::autosaveIfChanged);
  autosaveTimer_->start();
  // Every view change is a moment to autosave, too: a natural pause in the work.
  connect(this, &MainWindow::viewShown, this, &MainWindow::autosaveIfChanged);

  connect(cloudView_, &CloudView::instancePicked, this, &MainWindow::selectInstance);
  // While point pairs are picked, clicks in the image are picks, not selections.
  connect(imageView_, &ImageView::instanceClicked, this, [this](int i) {
    if (!isPlacing() && !instanceEdits_->isAdding()) selectInstance(i);
  });
  connect(imageView_, &ImageView::hypothesisClicked, this, [this](int i) {
    if (!isPlacing()) selectHypothesis(i);
  });
  connect(imageView_, &ImageView::hovered, this, &MainWindow::onHover);
  connect(imageView_, &ImageView::left, this, [this] { cursorLabel_->clear(); });
  connect(cloudView_, &CloudView::hypothesisPicked, this, &MainWindow::selectHypothesis);
  connect(cloudView_, &CloudView::pointPicked, this, [this](const Eigen::Vector3d& p) {
    cursorLabel_->setText(QString("point (%1, %2, %3) m")
                              .arg(decimalText(p.x(), 3))
                              .arg(decimalText(p.y(), 3))
                              .arg(decimalText(p.z(), 3)));
  });
  connect(instances_, &InstanceTable::instanceSelected, this, &MainWindow::selectInstance);
  connect(instances_, &InstanceTable::labelEdited, this, [this](int index, VisibilityLabel label) {
    selectInstance(index);
    setSelectedLabel(label);
  });
  connect(hypothesisTable_, &HypothesisTable::hypothesisSelected, this,
          &MainWindow::selectHypothesis);
  connect(breakdown_, &DetectionBreakdown::candidateSelected, this, [this](int cluster, int k) {
    const auto candidate =
        bundle_ && dataset_ ? candidateOverlay(*bundle_, *dataset_, cluster, k) : nullptr;
    cloudView_->setCandidate(candidate);
    imageView_->setCandidate(candidate);
  });

  resize(1500, 900);
  // Equal halves, whatever the views' size hints; sizes only stick once the window is laid out.
  QTimer::singleShot(0, this, [this] {
    const int half =
        (splitter_->orientation() == Qt::Horizontal ? splitter_->width() : splitter_->height()) / 2;
    splitter_->setSizes({half, half});
  });
  QSettings settings;
  restoreGeometry(settings.value("window/geometry").toByteArray());
  restoreState(settings.value("window/state").toByteArray());
  setTabbedViews(settings.value("window/tabbedViews", false).toBool());
}

MainWindow::~MainWindow() {
  // No worker may outlive the window with a job of it still running.
  jobs_->cancelAllAndWait();
  delete undoAdapter_;  // before the history it observes is destroyed with the members
  undoAdapter_ = nullptr;
}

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

bool MainWindow::confirmDiscard() {
  if (!hasUnsavedChanges() || !errorDialogs_) return true;
  QMessageBox box(QMessageBox::Question, "Unsaved corrections",
                  "The corrections have unsaved changes. Save them to the project first?",
                  QMessageBox::Save | QMessageBox::Discard | QMessageBox::Cancel, this);
  box.setDefaultButton(QMessageBox::Save);
  // Every answer by key: Alt+S, Alt+D, Esc (Qt's own Discard button has no mnemonic).
  box.button(QMessageBox::Save)->setText("&Save");
  box.button(QMessageBox::Discard)->setText("&Discard");
  box.button(QMessageBox::Cancel)->setText("Cancel");
  const auto answer = QMessageBox::StandardButton(box.exec());
  if (answer == QMessageBox::Cancel) return false;
  if (answer == QMessageBox::Discard) {
    discardAutosave();  // discarded work is not to be offered as a crash's
    return true;
  }
  QString file = projectFile_;
  if (file.isEmpty())
    file = QFileDialog::getSaveFileName(this, "Save project", {}, "GT Studio project (*.gtsproj)");
  return !file.isEmpty() && saveProject(file);
}

void MainWindow::closeEvent(QCloseEvent* event) {
  if (!confirmDiscard()) {
    event->ignore();
    return;
  }
  // A normal exit: the next start must not offer to restore this session.
  discardAutosave();
  QSettings settings;
  settings.setValue("window/geometry", saveGeometry());
  settings.setValue("window/state", saveState());
  settings.setValue("window/tabbedViews", tabs_->isVisible());
  event->accept();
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
  browser_->setHeaderLabels({"Scene / view", "Views", "Instances", "Review"});
  browser_->header()->setStretchLastSection(false);
  browser_->header()->setSectionResizeMode(QHeaderView::ResizeToContents);
  browser_->header()->setSectionResizeMode(0, QHeaderView::Stretch);
  browser_->setMinimumWidth(300);
  browser_->setUniformRowHeights(true);
  connect(browser_, &QTreeWidget::itemSelectionChanged, this, &MainWindow::onBrowserSelection);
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
  hypothesesSplit->addWidget(hypothesisTable_);
  hypothesesSplit->addWidget(breakdown_);
  makeDock("Hypotheses", "HypothesesDock", hypothesesSplit, Qt::RightDockWidgetArea);
  scores_ = new ScorePanel(this);
  makeDock("Scores", "ScoresDock", scores_, Qt::RightDockWidgetArea);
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

void MainWindow::exportDataset(const QString& format, const QString& folder, bool force) {
  exports_->exportDataset(format, folder, force);
}

void MainWindow::exportCorrected(const QString& folder, bool willow, bool bop, bool force) {
  exports_->exportCorrected(folder, willow, bop, force);
}

void MainWindow::snapSelected() {
  align_->snapSelected();
}
void MainWindow::startPlacement() {
  align_->startPlacement();
}
bool MainWindow::placementPick(int u, int v) {
  return align_->placementPick(u, v);
}
bool MainWindow::applyPlacement() {
  return align_->applyPlacement();
}
void MainWindow::cancelPlacement() {
  align_->cancelPlacement();
}
bool MainWindow::isPlacing() const {
  return align_->isPlacing();
}

void MainWindow::importResults(const QString& file) {
  detection_->importResults(file);
}
void MainWindow::setScoreThreshold(double minScore) {
  detection_->setScoreThreshold(minScore);
}
double MainWindow::scoreThreshold() const {
  return detection_->scoreThreshold();
}
const HypothesisSet* MainWindow::hypotheses() const {
  return detection_->hypotheses().get();
}
bool MainWindow::resultsAreARun() const {
  return detection_->isARun();
}

std::shared_ptr<const HypothesisSet> MainWindow::loadedHypotheses() const {
  return detection_->hypotheses();
}

void MainWindow::autoLabelDataset() {
  autoLabels_->labelDataset();
}

void MainWindow::scheduleRescore() {
  scoring_->schedule();
}

void MainWindow::rescore() {
  scoring_->rescore();
}

void MainWindow::showStatus(const QString& message, int milliseconds) {
  statusBar()->showMessage(message, milliseconds);
}

void MainWindow::reportError(const QString& message) {
  lastError_ = message;
  statusBar()->showMessage(message, 15000);
  if (errorDialogs_) QMessageBox::warning(this, "GT Studio", message);
}

void MainWindow::showUnexpectedError(const QString& message) {
  reportError("Unexpected error: " + message +
              "\n\nThe last action did not complete; your corrections are kept.");
}

std::shared_ptr<const View> MainWindow::currentView() const {
  return bundle_ ? bundle_->view : nullptr;
}

void MainWindow::applyBundle(std::shared_ptr<const ViewBundle> bundle) {
  // The very bundle shown (the cache had it: say a running detection landed other views) changes
  // nothing, and showing it again would drop the selection the user is working with.
  if (bundle == bundle_) return;
  const bool otherView = !bundle_ || bundle_->sceneIndex != bundle->sceneIndex ||
                         bundle_->viewIndex != bundle->viewIndex;
  if (otherView) {
    cancelPlacement();  // its points belong to the view it started on
    previewPose_.reset();
  }
  bundle_ = std::move(bundle);
  if (selectedInstance_ >= int(bundle_->view->instances.size())) selectedInstance_ = -1;
  selectedHypothesis_ = -1;
  cloudView_->setBundle(bundle_);
  imageView_->setBundle(bundle_, bundle_->hypothesisMasks);
  instances_->setBundle(bundle_, dataset_);
  hypothesisTable_->setBundle(bundle_);
  breakdown_->show(bundle_, -1);
  // An instance just added: select it (and snap it) now that the view shows it.
  if (selectWhenShown_ && document_) {
    const auto keys = document_->keys(bundle_->sceneIndex, bundle_->viewIndex);
    const auto it = std::find(keys.begin(), keys.end(), selectWhenShown_->first);
    if (it != keys.end()) {
      const bool snap = selectWhenShown_->second;
      selectWhenShown_.reset();
      selectInstance(int(it - keys.begin()));
      if (snap) align_->snapSelected();
      return;
    }
  }
  selectInstance(selectedInstance_);
}

QTreeWidgetItem* MainWindow::currentBrowserItem() const {
  QTreeWidgetItem* sceneItem = browser_->topLevelItem(currentScene_);
  return sceneItem && currentViewIndex_ >= 0 && currentViewIndex_ < sceneItem->childCount()
             ? sceneItem->child(currentViewIndex_)
             : nullptr;
}

void MainWindow::markBrowserItem(const QString& error) {
  QTreeWidgetItem* item = currentBrowserItem();
  if (!item) return;
  for (int c = 0; c < browser_->columnCount(); ++c) {
    item->setForeground(c, error.isEmpty() ? browser_->palette().brush(QPalette::Text)
                                           : QBrush(QColor(200, 40, 40)));
    item->setToolTip(c, error.isEmpty() ? QString() : "Cannot be loaded: " + error);
  }
}

void MainWindow::showEmptyView(const QString& error) {
  // The view the browser selects is the one shown, even when it cannot be loaded: the views and
  // docks go empty, so no key, click or edit can reach the instances of another view.
  cancelPlacement();
  previewPose_.reset();
  bundle_.reset();
  selectedInstance_ = selectedHypothesis_ = -1;
  cloudView_->setBundle(nullptr);
  imageView_->setBundle(nullptr);
  imageView_->setPlaceholderText("This view cannot be loaded:\n\n" + error);
  instances_->setBundle(nullptr, dataset_);
  hypothesisTable_->setBundle(nullptr);
  breakdown_->show(nullptr, -1);
  selectInstance(-1);
  markBrowserItem(error);
  statusLabel_->setText(QString("%1 — scene %2, view %3: cannot be loaded")
                            .arg(QString::fromStdString(dataset_->root().string()))
                            .arg(dataset_->scenes()[currentScene_].id)
                            .arg(dataset_->scenes()[currentScene_].views[currentViewIndex_].id));
  Q_EMIT viewLoadFailed(currentScene_, currentViewIndex_, error);
}

void MainWindow::selectInstance(int index) {
  if (!bundle_ || index >= int(bundle_->view->instances.size())) index = -1;
  if (index != selectedInstance_) cancelPlacement();
  selectedInstance_ = index;
  cloudView_->setSelectedInstance(index);
  imageView_->setSelectedInstance(index);
  instances_->selectInstance(index);
  properties_->showInstance(bundle_, dataset_.get(), index);
  updatePoseGizmo();
  Q_EMIT selectionChanged(index);
}

void MainWindow::selectHypothesis(int index) {
  if (!bundle_ || index >= int(bundle_->hypotheses.size())) index = -1;
  selectedHypothesis_ = index;
  cloudView_->setSelectedHypothesis(index);
  imageView_->setSelectedHypothesis(index);
  hypothesisTable_->selectHypothesis(index);
  breakdown_->show(bundle_, index);
  cloudView_->setCandidate(nullptr);
  imageView_->setCandidate(nullptr);
  if (index >= 0 && bundle_->hypotheses[index].matchedInstance >= 0)
    selectInstance(bundle_->hypotheses[index].matchedInstance);
}

void MainWindow::onHover(int u, int v, double depth, int instance) {
  if (u < 0) {
    cursorLabel_->clear();
    return;
  }
  QString text = QString("pixel (%1, %2)").arg(u).arg(v);
  if (depth > 0 && bundle_) {
    const Eigen::Vector3d p = bundle_->view->intrinsics.backproject(u, v, depth);
    text += QString("  depth %1 m  point (%2, %3, %4)")
                .arg(decimalText(depth, 3))
                .arg(decimalText(p.x(), 3))
                .arg(decimalText(p.y(), 3))
                .arg(decimalText(p.z(), 3));
  } else {
    text += "  no depth";
  }
  if (instance >= 0 && bundle_)
    text += QString("  object %1").arg(bundle_->view->instances[instance].objectId);
  cursorLabel_->setText(text);
}

}  // namespace gts::ui
