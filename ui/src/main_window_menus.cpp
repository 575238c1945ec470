// Main window: the menu bar, composed of the controllers' actions, and the View menu's own
// entries (layers, cloud colour, docks, tabs) and Help.
#include <QAction>
#include <QActionGroup>
#include <QApplication>
#include <QDockWidget>
#include <QKeySequence>
#include <QMenuBar>
#include <QMessageBox>

#include "gts/ui/align_controller.h"
#include "gts/ui/annotation_controller.h"
#include "gts/ui/auto_label_controller.h"
#include "gts/ui/cloud_view.h"
#include "gts/ui/detection_controller.h"
#include "gts/ui/evaluation_controller.h"
#include "gts/ui/export_controller.h"
#include "gts/ui/image_view.h"
#include "gts/ui/instance_edit_controller.h"
#include "gts/ui/main_window.h"
#include "gts/ui/measure_controller.h"
#include "gts/ui/navigation_controller.h"
#include "gts/ui/pose_edit_controller.h"
#include "gts/ui/project_controller.h"
#include "gts/ui/shortcuts_dialog.h"
#include "menu_action.h"

namespace gts::ui {

QAction* MainWindow::action(const QString& objectName) const {
  return findChild<QAction*>(objectName);
}

void MainWindow::buildMenus() {
  QMenu* file = menuBar()->addMenu("&File");
  projects_->addActions(file);
  file->addSeparator();
  file->addAction(exports_->exportAction());
  file->addSeparator();
  connect(addMenuAction(file, "actionQuit", "&Quit", QKeySequence::Quit), &QAction::triggered, this,
          &MainWindow::close);

  QMenu* edit = menuBar()->addMenu("&Edit");
  annotation_->addActions(edit);
  edit->addSeparator();
  instanceEdits_->addActions(edit);
  edit->addSeparator();
  edit->addAction(annotation_->autoLabelAction());
  edit->addAction(autoLabels_->datasetAction());
  edit->addAction(navigation_->nextReviewAction());

  QMenu* view = menuBar()->addMenu("&View");
  navigation_->addActions(view);
  view->addSeparator();
  measure_->addActions(view);
  view->addSeparator();
  connect(addMenuAction(view, "actionNextInstance", "Select next &instance", Qt::Key_N),
          &QAction::triggered, this, [this] {
            if (!bundle_ || bundle_->view->instances.empty()) return;
            selectInstance((selectedInstance_ + 1) % int(bundle_->view->instances.size()));
          });
  connect(addMenuAction(view, "actionFocusSelected", "&Focus selected instance", Qt::Key_F),
          &QAction::triggered, this, [this] {
            if (selectedInstance_ >= 0) cloudView_->focusInstance(selectedInstance_);
          });
  connect(addMenuAction(view, "actionResetCamera", "&Reset camera and zoom", Qt::Key_Home),
          &QAction::triggered, this, [this] {
            cloudView_->resetCamera();
            imageView_->fitToWindow();
          });
  QAction* tabbed = addMenuAction(view, "actionTabbedViews", "Views as &tabs", Qt::Key_F6);
  tabbed->setCheckable(true);
  connect(tabbed, &QAction::toggled, this, &MainWindow::setTabbedViews);

  // Layers of both views, one toggle each, with number-free shortcuts (1-4 are kept for
  // labelling).
  QMenu* layers = view->addMenu("&Layers");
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
    QAction* a = addMenuAction(layers, l.name, l.text, l.key);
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
      {"actionLayerSolutionResidual", "2D: verification res&idual (the kept hypotheses' depth)",
       ImageLayer::SolutionResidual, Qt::SHIFT | Qt::Key_I, false},
  };
  for (const auto& l : layers2) {
    QAction* a = addMenuAction(layers, l.name, l.text, l.key);
    a->setCheckable(true);
    a->setChecked(l.on);
    imageView_->setLayerVisible(l.layer, l.on);
    const ImageLayer layer = l.layer;
    connect(a, &QAction::toggled, this,
            [this, layer](bool on) { imageView_->setLayerVisible(layer, on); });
  }
  QMenu* colour = view->addMenu("Cloud &colour");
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
  view->addSeparator();
  for (QDockWidget* dock : findChildren<QDockWidget*>())
    view->addAction(dock->toggleViewAction());

  QMenu* pose = menuBar()->addMenu("&Pose");
  pose->setObjectName("menuPose");
  poseEdits_->addActions(pose, *align_);

  QMenu* detection = menuBar()->addMenu("&Detection");
  detection_->addActions(detection);

  QMenu* evaluation = menuBar()->addMenu("E&valuation");
  evaluation->setObjectName("menuEvaluation");
  evaluation_->addActions(evaluation);

  QMenu* help = menuBar()->addMenu("&Help");
  connect(addMenuAction(help, "actionShortcuts", "&Keyboard shortcuts", QKeySequence::HelpContents),
          &QAction::triggered, this, &MainWindow::showShortcuts);
  connect(addMenuAction(help, "actionAbout", "&About GT Studio", {}), &QAction::triggered, this,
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

}  // namespace gts::ui
