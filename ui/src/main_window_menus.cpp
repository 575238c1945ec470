// Main window: menus, shortcuts and the recent-datasets list.
#include <QAction>
#include <QActionGroup>
#include <QApplication>
#include <QDockWidget>
#include <QFileDialog>
#include <QKeySequence>
#include <QMenuBar>
#include <QMessageBox>
#include <QSettings>
#include <QUndoStack>

#include "gts/ui/auto_label_controller.h"
#include "gts/ui/cloud_view.h"
#include "gts/ui/detection_controller.h"
#include "gts/ui/export_controller.h"
#include "gts/ui/image_view.h"
#include "gts/ui/instance_edit_controller.h"
#include "gts/ui/main_window.h"
#include "gts/ui/shortcuts_dialog.h"

namespace gts::ui {

namespace {
QAction* makeAction(QMenu* menu, const QString& name, const QString& text,
                    const QKeySequence& shortcut) {
  QAction* a = menu->addAction(text);
  a->setObjectName(name);
  a->setShortcut(shortcut);
  a->setShortcutContext(Qt::ApplicationShortcut);
  return a;
}
}  // namespace

QAction* MainWindow::action(const QString& objectName) const {
  return findChild<QAction*>(objectName);
}

void MainWindow::buildMenus() {
  QMenu* file = menuBar()->addMenu("&File");
  connect(makeAction(file, "actionOpenDataset", "&Open dataset…", QKeySequence::Open),
          &QAction::triggered, this, [this] {
            if (!confirmDiscard()) return;
            const QString dir = QFileDialog::getExistingDirectory(
                this, "Open dataset (Willow/Challenge, BOP or a folder of PCD files)");
            if (!dir.isEmpty()) openDataset(dir);
          });
  recentMenu_ = file->addMenu("Open &recent");
  file->addSeparator();
  connect(makeAction(file, "actionOpenProject", "Open &project…", Qt::CTRL | Qt::SHIFT | Qt::Key_O),
          &QAction::triggered, this, [this] {
            if (!confirmDiscard()) return;
            const QString f = QFileDialog::getOpenFileName(this, "Open project", {},
                                                           "GT Studio projects (*.gtsproj)");
            if (!f.isEmpty()) openProject(f);
          });
  auto saveAs = [this] {
    QString f = QFileDialog::getSaveFileName(this, "Save project as", projectFile_,
                                             "GT Studio projects (*.gtsproj)");
    if (f.isEmpty()) return;
    if (!f.endsWith(".gtsproj")) f += ".gtsproj";
    saveProject(f);
  };
  connect(makeAction(file, "actionSaveProject", "&Save project", QKeySequence::Save),
          &QAction::triggered, this, [this, saveAs] {
            if (projectFile_.isEmpty())
              saveAs();
            else
              saveProject(projectFile_);
          });
  connect(makeAction(file, "actionSaveProjectAs", "Save project &as…", QKeySequence::SaveAs),
          &QAction::triggered, this, saveAs);
  refreshRecentMenu();
  file->addSeparator();
  file->addAction(exports_->exportAction());
  file->addSeparator();
  connect(makeAction(file, "actionQuit", "&Quit", QKeySequence::Quit), &QAction::triggered, this,
          &MainWindow::close);

  QMenu* edit = menuBar()->addMenu("&Edit");
  QAction* undo = undoStack_->createUndoAction(this, "&Undo");
  undo->setObjectName("actionUndo");
  undo->setShortcut(QKeySequence::Undo);
  QAction* redo = undoStack_->createRedoAction(this, "&Redo");
  redo->setObjectName("actionRedo");
  redo->setShortcut(QKeySequence::Redo);
  edit->addAction(undo);
  edit->addAction(redo);
  edit->addSeparator();
  // Keys 1-4 set the selected instance's visibility label (a manual, undoable edit).
  const std::pair<const char*, VisibilityLabel> labels[] = {
      {"Label &visible", VisibilityLabel::Visible},
      {"Label &partly visible", VisibilityLabel::Partial},
      {"Label &fully occluded", VisibilityLabel::FullyOccluded},
      {"Label &ignore", VisibilityLabel::Ignore}};
  const char* names[] = {"actionLabelVisible", "actionLabelPartial", "actionLabelOccluded",
                         "actionLabelIgnore"};
  for (int i = 0; i < 4; ++i) {
    const VisibilityLabel label = labels[i].second;
    connect(makeAction(edit, names[i], labels[i].first, Qt::Key_1 + i), &QAction::triggered, this,
            [this, label] { setSelectedLabel(label); });
  }
  edit->addSeparator();
  instanceEdits_->addActions(edit);
  edit->addSeparator();
  connect(makeAction(edit, "actionApplyAutoLabels", "Apply &automatic labels to this view",
                     Qt::CTRL | Qt::Key_L),
          &QAction::triggered, this, &MainWindow::applyAutoLabels);
  edit->addAction(autoLabels_->datasetAction());
  connect(
      makeAction(edit, "actionNextReview", "Next instance needing &review", Qt::CTRL | Qt::Key_R),
      &QAction::triggered, this, &MainWindow::selectNextNeedingReview);

  viewMenu_ = menuBar()->addMenu("&View");
  connect(makeAction(viewMenu_, "actionNextView", "&Next view", Qt::Key_PageDown),
          &QAction::triggered, this, [this] { stepView(+1); });
  connect(makeAction(viewMenu_, "actionPreviousView", "&Previous view", Qt::Key_PageUp),
          &QAction::triggered, this, [this] { stepView(-1); });
  connect(makeAction(viewMenu_, "actionNextScene", "Next &scene", Qt::CTRL | Qt::Key_PageDown),
          &QAction::triggered, this, [this] { stepScene(+1); });
  connect(
      makeAction(viewMenu_, "actionPreviousScene", "Previous s&cene", Qt::CTRL | Qt::Key_PageUp),
      &QAction::triggered, this, [this] { stepScene(-1); });
  viewMenu_->addSeparator();
  connect(makeAction(viewMenu_, "actionNextInstance", "Select next &instance", Qt::Key_N),
          &QAction::triggered, this, [this] {
            if (!bundle_ || bundle_->view->instances.empty()) return;
            selectInstance((selectedInstance_ + 1) % int(bundle_->view->instances.size()));
          });
  connect(makeAction(viewMenu_, "actionFocusSelected", "&Focus selected instance", Qt::Key_F),
          &QAction::triggered, this, [this] {
            if (selectedInstance_ >= 0) cloudView_->focusInstance(selectedInstance_);
          });
  connect(makeAction(viewMenu_, "actionResetCamera", "&Reset camera and zoom", Qt::Key_Home),
          &QAction::triggered, this, [this] {
            cloudView_->resetCamera();
            imageView_->fitToWindow();
          });
  QAction* tabbed = makeAction(viewMenu_, "actionTabbedViews", "Views as &tabs", Qt::Key_F6);
  tabbed->setCheckable(true);
  connect(tabbed, &QAction::toggled, this, &MainWindow::setTabbedViews);

  // Layers of both views, one toggle each, with number-free shortcuts (1-4 are kept for
  // labelling).
  QMenu* layers = viewMenu_->addMenu("&Layers");
  struct Layer3 {
    const char* name;
    const char* text;
    SceneLayer layer;
    QKeySequence key;
  };
  const Layer3 layers3[] = {
      {"actionLayerCloud", "3D: &cloud", SceneLayer::Cloud, Qt::SHIFT | Qt::Key_C},
      {"actionLayerMeshes", "3D: ground-truth &meshes", SceneLayer::GroundTruth,
       Qt::SHIFT | Qt::Key_M},
      {"actionLayerHypotheses3d", "3D: &hypotheses", SceneLayer::Hypotheses, Qt::SHIFT | Qt::Key_H},
      {"actionLayerFrustum", "3D: camera &frustum", SceneLayer::Frustum, {}},
      {"actionLayerTable", "3D: &table plane", SceneLayer::TablePlane, {}},
  };
  for (const auto& l : layers3) {
    QAction* a = makeAction(layers, l.name, l.text, l.key);
    a->setCheckable(true);
    a->setChecked(true);
    const SceneLayer layer = l.layer;
    connect(a, &QAction::toggled, this,
            [this, layer](bool on) { cloudView_->setLayerVisible(layer, on); });
  }
  layers->addSeparator();
  struct Layer2 {
    const char* name;
    const char* text;
    ImageLayer layer;
    QKeySequence key;
    bool on;
  };
  const Layer2 layers2[] = {
      {"actionLayerContours", "2D: &contours", ImageLayer::Contours, Qt::SHIFT | Qt::Key_O, true},
      {"actionLayerVisible", "2D: &visible / occluded parts", ImageLayer::VisibleParts,
       Qt::SHIFT | Qt::Key_V, true},
      {"actionLayerBoxes", "2D: &boxes", ImageLayer::Boxes, Qt::SHIFT | Qt::Key_B, true},
      {"actionLayerLabels", "2D: &labels", ImageLayer::Labels, Qt::SHIFT | Qt::Key_L, true},
      {"actionLayerResidual", "2D: depth &residual", ImageLayer::Residual, Qt::SHIFT | Qt::Key_R,
       false},
      {"actionLayerHypotheses2d", "2D: h&ypotheses", ImageLayer::Hypotheses, Qt::SHIFT | Qt::Key_Y,
       true},
      {"actionLayerClusters", "2D: detector's cl&usters", ImageLayer::Clusters,
       Qt::SHIFT | Qt::Key_U, false},
  };
  for (const auto& l : layers2) {
    QAction* a = makeAction(layers, l.name, l.text, l.key);
    a->setCheckable(true);
    a->setChecked(l.on);
    imageView_->setLayerVisible(l.layer, l.on);
    const ImageLayer layer = l.layer;
    connect(a, &QAction::toggled, this,
            [this, layer](bool on) { imageView_->setLayerVisible(layer, on); });
  }
  QMenu* colour = viewMenu_->addMenu("Cloud &colour");
  auto* group = new QActionGroup(this);
  const std::pair<const char*, CloudColorMode> modes[] = {
      {"By &RGB", CloudColorMode::Rgb},
      {"By &depth", CloudColorMode::Depth},
      {"By &height above table", CloudColorMode::Height}};
  for (const auto& [text, mode] : modes) {
    QAction* a = colour->addAction(text);
    a->setCheckable(true);
    a->setChecked(mode == CloudColorMode::Rgb);
    group->addAction(a);
    const CloudColorMode m = mode;
    connect(a, &QAction::triggered, this, [this, m] { cloudView_->setColorMode(m); });
  }
  viewMenu_->addSeparator();
  for (QDockWidget* dock : findChildren<QDockWidget*>())
    viewMenu_->addAction(dock->toggleViewAction());

  buildPoseMenu();

  QMenu* detection = menuBar()->addMenu("&Detection");
  detection_->addActions(detection);

  QMenu* help = menuBar()->addMenu("&Help");
  connect(makeAction(help, "actionShortcuts", "&Keyboard shortcuts", QKeySequence::HelpContents),
          &QAction::triggered, this, &MainWindow::showShortcuts);
  connect(makeAction(help, "actionAbout", "&About GT Studio", {}), &QAction::triggered, this,
          [this] {
            QMessageBox::about(this, "About GT Studio",
                               "<b>GT Studio 0.1</b><p>Inspect detections, relabel occluded "
                               "objects and export corrected ground truth of RGB-D "
                               "object-instance datasets (Willow/Challenge, BOP, PCD "
                               "folders).</p>");
          });
}

void MainWindow::showShortcuts() {
  ShortcutsDialog dialog(findChildren<QAction*>(), this);
  dialog.exec();
}

void MainWindow::addRecent(const QString& path) {
  QSettings settings;
  QStringList recent = settings.value("recentDatasets").toStringList();
  recent.removeAll(path);
  recent.prepend(path);
  while (recent.size() > 10)
    recent.removeLast();
  settings.setValue("recentDatasets", recent);
  refreshRecentMenu();
}

void MainWindow::refreshRecentMenu() {
  recentMenu_->clear();
  const QStringList recent = QSettings().value("recentDatasets").toStringList();
  for (const QString& path : recent)
    connect(recentMenu_->addAction(path), &QAction::triggered, this, [this, path] {
      if (confirmDiscard()) openDataset(path);
    });
  recentMenu_->setEnabled(!recent.isEmpty());
}

}  // namespace gts::ui
