// Main window: the menu bar, composed of the controllers' actions, and the View menu's own
// entries (selection, camera, docks, tabs) and Help.
#include <QAction>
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
#include "gts/ui/view_layers_controller.h"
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

  layers_->addActions(view);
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
