// Main window: composing the views, docks and controllers; showing the view loaded; the
// synchronised selection.
#include "gts/ui/main_window.h"

#include <QCloseEvent>
#include <QDockWidget>
#include <QHeaderView>
#include <QLabel>
#include <QMessageBox>
#include <QSettings>
#include <QSplitter>
#include <QStatusBar>
#include <QTabWidget>
#include <QTimer>
#include <QTreeWidget>

#include "cursor_readout.h"
#include "gts/annotate/document.h"
#include "gts/annotate/history.h"
#include "gts/dataset/dataset.h"
#include "gts/ui/align_controller.h"
#include "gts/ui/annotation_controller.h"
#include "gts/ui/auto_label_controller.h"
#include "gts/ui/cloud_view.h"
#include "gts/ui/detection_breakdown.h"
#include "gts/ui/detection_controller.h"
#include "gts/ui/evaluation_controller.h"
#include "gts/ui/export_controller.h"
#include "gts/ui/hypothesis_table.h"
#include "gts/ui/image_view.h"
#include "gts/ui/instance_edit_controller.h"
#include "gts/ui/instance_table.h"
#include "gts/ui/job_manager.h"
#include "gts/ui/jobs_bar.h"
#include "gts/ui/measure_controller.h"
#include "gts/ui/navigation_controller.h"
#include "gts/ui/pose_edit_controller.h"
#include "gts/ui/project_controller.h"
#include "gts/ui/properties_panel.h"
#include "gts/ui/score_controller.h"
#include "gts/ui/score_panel.h"
#include "gts/ui/split_layout.h"
#include "gts/ui/view_bundle.h"
#include "gts/ui/view_layers_controller.h"
#include "pending_selection.h"

namespace gts::ui {

MainWindow::MainWindow(QWidget* parent) : QMainWindow(parent) {
  setWindowTitle("GT Studio");
  setObjectName("MainWindow");
  jobs_ = new JobManager(this);
  pending_ = std::make_unique<PendingSelection>();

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
  buildStatusBar();

  // The controllers, each with its concern's actions and state; the window relays their
  // signals and shows what they load.
  annotation_ = new AnnotationController(*this, this);
  connect(annotation_, &AnnotationController::edited, this, &MainWindow::rebuildCurrentView);
  detection_ = new DetectionController(*this, this);
  connect(detection_, &DetectionController::resultsChanged, this, &MainWindow::rebuildCurrentView);
  connect(detection_, &DetectionController::hypothesesImported, this,
          &MainWindow::hypothesesImported);
  connect(detection_, &DetectionController::importFailed, this, &MainWindow::importFailed);
  navigation_ = new NavigationController(*this, *detection_, browser_, statusLabel_, this);
  connect(navigation_, &NavigationController::datasetOpened, this, &MainWindow::onDatasetOpened);
  connect(navigation_, &NavigationController::openFailed, this, [this](const QString& error) {
    projects_->dropPending();
    reportError("Cannot open dataset: " + error);
    Q_EMIT openFailed(error);
  });
  connect(navigation_, &NavigationController::bundleLoaded, this, &MainWindow::applyBundle);
  connect(navigation_, &NavigationController::viewShown, this, &MainWindow::viewShown);
  connect(navigation_, &NavigationController::viewLoadFailed, this,
          [this](int scene, int view, const QString& error) {
            showEmptyView(error);
            Q_EMIT viewLoadFailed(scene, view, error);
          });
  projects_ = new ProjectController(*this, *navigation_, *annotation_, *detection_, this);
  connect(projects_, &ProjectController::projectOpened, this, &MainWindow::projectOpened);
  connect(projects_, &ProjectController::openFailed, this, &MainWindow::openFailed);
  connect(projects_, &ProjectController::autosaved, this, &MainWindow::autosaved);
  exports_ = new ExportController(*this, this);
  connect(exports_, &ExportController::exported, this, &MainWindow::exported);
  connect(exports_, &ExportController::exportFailed, this, &MainWindow::exportFailed);
  autoLabels_ = new AutoLabelController(*this, this);
  connect(autoLabels_, &AutoLabelController::datasetLabelled, this,
          &MainWindow::datasetAutoLabelled);
  scoring_ = new ScoreController(*this, scores_, this);
  connect(scoring_, &ScoreController::rescored, this, &MainWindow::rescored);
  connect(detection_, &DetectionController::scoresStale, scoring_, &ScoreController::schedule);
  evaluation_ =
      new EvaluationController(*this, *detection_, *navigation_, dashboard_, failureBrowser_, this);
  connect(evaluation_, &EvaluationController::evaluated, this, [this] {
    // The dashboard in front, the failures a tab away.
    for (const char* name : {"FailuresDock", "EvaluationDock"})
      if (auto* dock = findChild<QDockWidget*>(name)) {
        dock->show();
        dock->raise();
      }
    Q_EMIT evaluated();
  });
  align_ = new AlignController(*this, imageView_, properties_, this);
  connect(align_, &AlignController::snapped, this, &MainWindow::snapped);
  measure_ = new MeasureController(*this, cloudView_, imageView_, this);
  // Measuring and placing by point pairs both take the image's clicks: one at a time.
  connect(align_, &AlignController::placementActive, this, [this](bool on) {
    if (on) measure_->setMeasuring(false);
  });
  connect(measure_, &MeasureController::measuringChanged, this, [this](bool on) {
    if (on) align_->cancelPlacement();
  });
  poseEdits_ =
      new PoseEditController(*this, *navigation_, cloudView_, imageView_, properties_, this);
  instanceEdits_ = new InstanceEditController(*this, imageView_, this);
  connect(instanceEdits_, &InstanceEditController::added, this,
          [this](int objectId, int instanceIndex, bool snap) {
            if (!bundle_) return;
            selectWhenShown(
                {bundle_->view->sceneId, bundle_->view->viewId, objectId, instanceIndex}, snap);
          });
  layers_ = new ViewLayersController(cloudView_, imageView_, this);
  buildMenus();
  connectSelection();

  resize(1500, 900);
  QSettings settings;
  restoreGeometry(settings.value("window/geometry").toByteArray());
  const bool restored = restoreState(settings.value("window/state").toByteArray());
  setTabbedViews(settings.value("window/tabbedViews", false).toBool());
  // Equal halves, whatever the views' size hints; sizes only stick once the window is laid out.
  sizeDocksToColumns_ = !restored;
  QTimer::singleShot(0, this, [this, restored] {
    // The first time, the left docks get the width their columns need (the Dataset dock's
    // Review and Detected, the Instances dock's Visible and Computed): the stacked views are
    // bound by their height, so the image loses nothing by it. 400 px until the first view's
    // rows say how wide the Instances dock's columns are (applyBundle).
    if (!restored) resizeDocks({findChild<QDockWidget*>("DatasetDock")}, {400}, Qt::Horizontal);
    const int half =
        (splitter_->orientation() == Qt::Horizontal ? splitter_->width() : splitter_->height()) / 2;
    splitter_->setSizes({half, half});
  });
}

MainWindow::~MainWindow() {
  // No worker may outlive the window with a job of it still running.
  jobs_->cancelAllAndWait();
}

void MainWindow::connectSelection() {
  connect(cloudView_, &CloudView::instancePicked, this, &MainWindow::selectInstance);
  // While point pairs are picked, clicks in the image are picks, not selections.
  connect(imageView_, &ImageView::instanceClicked, this, [this](int i) {
    if (!isPlacing() && !instanceEdits_->isAdding() && !measure_->isMeasuring()) selectInstance(i);
  });
  // A hypothesis the user picks replaces one the failure browser asked for.
  const auto userSelectsHypothesis = [this](int i) {
    pending_->dropHypothesis();
    selectHypothesis(i);
  };
  connect(imageView_, &ImageView::hypothesisClicked, this, [this, userSelectsHypothesis](int i) {
    if (!isPlacing() && !measure_->isMeasuring()) userSelectsHypothesis(i);
  });
  connect(imageView_, &ImageView::hovered, this, &MainWindow::onHover);
  connect(imageView_, &ImageView::left, this, [this] { cursorLabel_->clear(); });
  connect(cloudView_, &CloudView::hypothesisPicked, this, userSelectsHypothesis);
  connect(cloudView_, &CloudView::pointPicked, this,
          [this](const Eigen::Vector3d& p) { cursorLabel_->setText(pointReadout(p)); });
  connect(instances_, &InstanceTable::instanceSelected, this, &MainWindow::selectInstance);
  connect(instances_, &InstanceTable::labelEdited, this, [this](int index, VisibilityLabel label) {
    selectInstance(index);
    annotation_->setSelectedLabel(label);
  });
  connect(hypothesisTable_, &HypothesisTable::hypothesisSelected, this, userSelectsHypothesis);
  connect(breakdown_, &DetectionBreakdown::candidateSelected, this, [this](int cluster, int k) {
    const auto dataset = openDatasetPtr();
    const auto candidate =
        bundle_ && dataset ? candidateOverlay(*bundle_, *dataset, cluster, k) : nullptr;
    cloudView_->setCandidate(candidate);
    imageView_->setCandidate(candidate);
  });
}

void MainWindow::onDatasetOpened(const QString& path) {
  const auto dataset = navigation_->dataset();
  // The corrections to start from: a project's being opened, else none.
  annotation_->reset(dataset, projects_->datasetReplaced(path));
  bundle_.reset();
  selectedInstance_ = selectedHypothesis_ = -1;
  pending_->clear();
  std::map<int, QString> names;
  for (const ObjectModel& m : dataset->models())
    names[m.id] = QString::fromStdString(m.name);
  imageView_->setObjectNames(names);
  detection_->clear();
  scoring_->schedule();  // clears the scores of the previous dataset
  Q_EMIT datasetOpened(path);
  if (!projects_->restorePending(path)) navigation_->showFirstView();
}

void MainWindow::rebuildCurrentView() {
  // Whatever made the view stale moves the scores, too.
  scoring_->schedule();
  navigation_->reshowCurrentView();
}

void MainWindow::closeEvent(QCloseEvent* event) {
  if (!projects_->confirmDiscard()) {
    event->ignore();
    return;
  }
  // A normal exit: the next start must not offer to restore this session.
  projects_->discardAutosave();
  QSettings settings;
  settings.setValue("window/geometry", saveGeometry());
  settings.setValue("window/state", saveState());
  settings.setValue("window/tabbedViews", tabs_->isVisible());
  event->accept();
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

void MainWindow::applyBundle(std::shared_ptr<const ViewBundle> bundle) {
  // The very bundle shown (the cache had it: say a running detection landed other views) changes
  // nothing, and showing it again would drop the selection the user is working with.
  if (bundle == bundle_) {
    selectPendingHypothesis();  // a request kept for this load ends here
    return;
  }
  const bool otherView = !bundle_ || bundle_->sceneIndex != bundle->sceneIndex ||
                         bundle_->viewIndex != bundle->viewIndex;
  if (otherView) {
    align_->cancelPlacement();  // its points belong to the view it started on
    poseEdits_->dropPreview();
    measure_->viewChanged();
  }
  bundle_ = std::move(bundle);
  if (selectedInstance_ >= int(bundle_->view->instances.size())) selectedInstance_ = -1;
  selectedHypothesis_ = -1;
  cloudView_->setBundle(bundle_);
  imageView_->setBundle(bundle_, bundle_->hypothesisMasks);
  instances_->setBundle(bundle_, navigation_->dataset());
  if (sizeDocksToColumns_ && isVisible() && bundle_ && bundle_->view &&
      !bundle_->view->instances.empty()) {
    // Once, for a window whose layout was not restored: wide enough for the Computed column,
    // at most a third of the window.
    sizeDocksToColumns_ = false;
    auto* dock = findChild<QDockWidget*>("DatasetDock");
    const int needed = instances_->widthShowing(InstanceTableModel::Rendered) +
                       (dock->width() - instances_->width());
    if (needed > dock->width())
      resizeDocks({dock}, {std::min(needed, width() / 3)}, Qt::Horizontal);
  }
  hypothesisTable_->setBundle(bundle_);
  breakdown_->show(bundle_, -1);
  // An instance just added: select it (and snap it) now that the view shows it.
  if (const AnnotationDocument* document = annotation_->document())
    if (const auto asked =
            pending_->takeInstance(document->keys(bundle_->sceneIndex, bundle_->viewIndex))) {
      selectInstance(asked->first);
      if (asked->second) align_->snapSelected();
      return;
    }
  selectInstance(selectedInstance_);
  selectPendingHypothesis();
}

void MainWindow::selectPendingHypothesis() {
  // A hypothesis asked for (the failure browser): select it, its breakdown in view.
  if (!bundle_) return;
  const int index = pending_->takeHypothesis(
      *bundle_, navigation_->showPending(bundle_->sceneIndex, bundle_->viewIndex));
  if (index < 0) return;
  selectHypothesis(index);
  if (auto* dock = findChild<QDockWidget*>("HypothesesDock")) {
    dock->show();
    dock->raise();
  }
}

void MainWindow::showEmptyView(const QString& error) {
  // The view the browser selects is the one shown, even when it cannot be loaded: the views and
  // docks go empty, so no key, click or edit can reach the instances of another view.
  align_->cancelPlacement();
  poseEdits_->dropPreview();
  bundle_.reset();
  selectedInstance_ = selectedHypothesis_ = -1;
  cloudView_->setBundle(nullptr);
  imageView_->setBundle(nullptr);
  imageView_->setPlaceholderText("This view cannot be loaded:\n\n" + error);
  instances_->setBundle(nullptr, navigation_->dataset());
  hypothesisTable_->setBundle(nullptr);
  breakdown_->show(nullptr, -1);
  selectInstance(-1);
}

void MainWindow::selectInstance(int index) {
  if (!bundle_ || index >= int(bundle_->view->instances.size())) index = -1;
  if (index != selectedInstance_) align_->cancelPlacement();
  selectedInstance_ = index;
  cloudView_->setSelectedInstance(index);
  imageView_->setSelectedInstance(index);
  instances_->selectInstance(index);
  properties_->showInstance(bundle_, navigation_->dataset().get(), index);
  poseEdits_->updateGizmo();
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
  if (u < 0)
    cursorLabel_->clear();
  else
    cursorLabel_->setText(pixelReadout(bundle_.get(), u, v, depth, instance));
}

}  // namespace gts::ui
