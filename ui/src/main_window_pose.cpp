// Main window: pose correction of the selected ground-truth instance - keyboard nudges, numbers
// typed into the Properties dock, and the live preview while a pose is dragged. Every change is
// one SetPoseCommand: undoable, logged, and (where the views have camera poses) applied to the
// same object in every view of the scene.
#include <QAction>
#include <QElapsedTimer>
#include <QMenuBar>
#include <QStatusBar>
#include <QTimer>
#include <cmath>

#include "gts/annotate/commands.h"
#include "gts/annotate/document.h"
#include "gts/annotate/history.h"
#include "gts/common/error.h"
#include "gts/dataset/dataset.h"
#include "gts/ui/align_controller.h"
#include "gts/ui/cloud_view.h"
#include "gts/ui/image_view.h"
#include "gts/ui/instance_table.h"
#include "gts/ui/main_window.h"
#include "gts/ui/properties_panel.h"
#include "gts/ui/view_bundle.h"
#include "number_text.h"

namespace gts::ui {

namespace {
constexpr double kNudgeMetres = 0.001;          // 1 mm
constexpr double kNudgeRadians = M_PI / 180.0;  // 1 degree
}  // namespace

std::optional<InstanceKey> MainWindow::selectedKey() const {
  if (!document_ || !bundle_ || selectedInstance_ < 0) return std::nullopt;
  const auto keys = document_->keys(bundle_->sceneIndex, bundle_->viewIndex);
  if (selectedInstance_ >= int(keys.size())) return std::nullopt;
  return keys[selectedInstance_];
}

Eigen::Vector3d MainWindow::selectedCentre() const {
  // The pivot of rotations: the model's bounding-box centre, posed - turning an object about its
  // middle is what a user means; its model origin may lie anywhere.
  const auto& mesh = bundle_->meshes[selectedInstance_];
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  if (mesh && !mesh->empty()) centre = 0.5 * (mesh->minCorner() + mesh->maxCorner()).cast<double>();
  return selectedPose() * centre;
}

Eigen::Isometry3d MainWindow::selectedPose() const {
  // The document's, not the bundle's: the bundle of the last edit may still be being built,
  // and a quick second nudge must start where the first one ended.
  const auto key = selectedKey();
  const auto inst = key ? document_->instance(*key) : std::nullopt;
  return inst ? inst->pose : bundle_->view->instances[selectedInstance_].pose;
}

bool MainWindow::setSelectedPose(const Eigen::Isometry3d& pose, const QString& why) {
  return applySelectedPose(pose, why, false);
}

bool MainWindow::applySelectedPose(const Eigen::Isometry3d& pose, const QString& why,
                                   bool mergeWithLast) {
  const auto key = selectedKey();
  if (!key) return false;
  auto command = std::make_unique<SetPoseCommand>(*key, pose, why.toStdString());
  SetPoseCommand* raw = command.get();
  try {
    const bool done = mergeWithLast ? history_->executeMerged(std::move(command))
                                    : history_->execute(std::move(command));
    if (!done) return false;
  } catch (const std::exception& e) {
    reportError("Cannot change the pose: " + QString::fromUtf8(e.what()));
    return false;
  }
  lastPoseCommand_ = raw;
  const int views = int(raw->affected().size());
  statusBar()->showMessage(views > 1 ? QString("Pose changed in %1 views of the scene").arg(views)
                                     : QString("Pose changed"),
                           4000);
  return true;
}

void MainWindow::nudgeSelected(const Eigen::Vector3d& translation,
                               const Eigen::Vector3d& rotation) {
  if (!selectedKey()) return;
  const Eigen::Isometry3d pose = selectedPose();
  // Both in the camera frame, as the user sees the scene through the sensor; rotations about the
  // object's centre.
  const Eigen::Vector3d c = selectedCentre();
  Eigen::Isometry3d delta = Eigen::Isometry3d::Identity();
  if (rotation.norm() > 0)
    delta = Eigen::Translation3d(c) * Eigen::AngleAxisd(rotation.norm(), rotation.normalized()) *
            Eigen::Translation3d(-c);
  delta.pretranslate(translation);
  // A run of nudges of one instance, each within 2 s of the one before, is one undo step (and
  // one change in the log): the user is walking one pose into place.
  const std::size_t top = history_->index();
  const bool run = top > 0 && top == history_->count() &&
                   history_->command(top - 1) == lastNudge_ && lastNudgeKey_ == selectedKey() &&
                   lastNudgeTime_.isValid() && lastNudgeTime_.elapsed() < nudgeRunMs_;
  if (applySelectedPose(delta * pose, "nudge", run)) {
    lastNudge_ = lastPoseCommand_;
    lastNudgeKey_ = selectedKey();
    lastNudgeTime_.restart();
  }
}

void MainWindow::updatePoseGizmo() {
  const bool show = gizmoEnabled_ && bundle_ && selectedInstance_ >= 0 &&
                    selectedInstance_ < int(bundle_->meshes.size()) &&
                    bundle_->meshes[selectedInstance_];
  if (!show) {
    if (cloudView_->isPoseGizmoVisible()) cloudView_->hidePoseGizmo();
    return;
  }
  const GtInstance& g = bundle_->view->instances[selectedInstance_];
  const ObjectModel* m = dataset_->model(g.objectId);
  const double size =
      m && m->diameter > 0 ? m->diameter : bundle_->meshes[selectedInstance_]->diameter();
  cloudView_->showPoseGizmo(g.pose, size);
}

void MainWindow::previewPose(const Eigen::Isometry3d& pose) {
  // Mouse moves come faster than a preview is built: keep the newest pose and build once the
  // event loop is free again, so the preview never lags behind a queue of stale poses.
  previewPose_ = pose;
  previewFor_ = bundle_
                    ? std::make_tuple(bundle_->sceneIndex, bundle_->viewIndex, selectedInstance_)
                    : std::make_tuple(-1, -1, -1);
  if (previewScheduled_) return;
  previewScheduled_ = true;
  QTimer::singleShot(0, this, [this] {
    previewScheduled_ = false;
    if (!previewPose_ || !bundle_ || selectedInstance_ < 0 || !builder_) return;
    // A drag cancelled by a change of view or selection must not preview on the new one.
    if (previewFor_ != std::make_tuple(bundle_->sceneIndex, bundle_->viewIndex, selectedInstance_))
      return;
    const Eigen::Isometry3d pose = *previewPose_;
    previewPose_.reset();
    // The current view with the dragged pose: rendered visibility, residual and matches as they
    // would be, built here on the GUI thread (a few ms) and never cached.
    BundleBuilder::HypothesisInput input = inputFor(bundle_->sceneIndex, bundle_->viewIndex);
    if (!input.instances || selectedInstance_ >= int(input.instances->size())) return;
    (*input.instances)[selectedInstance_].pose = pose;
    QElapsedTimer timer;
    timer.start();
    std::shared_ptr<const ViewBundle> preview;
    try {
      preview = builder_->build(bundle_->sceneIndex, bundle_->viewIndex, input);
    } catch (const std::exception& e) {
      statusBar()->showMessage("Preview failed: " + QString::fromUtf8(e.what()), 5000);
      return;
    }
    imageView_->setBundle(preview, preview->hypothesisMasks);
    imageView_->setSelectedInstance(selectedInstance_);
    properties_->showInstance(preview, dataset_.get(), selectedInstance_);
    ++previewCount_;
    previewSeconds_ += timer.nsecsElapsed() / 1e9;
    const std::size_t i = std::size_t(selectedInstance_);
    if (i < preview->autoFraction.size() && preview->autoFraction[i] >= 0)
      statusBar()->showMessage(
          QString("Dragging: %1 % visible").arg(decimalText(preview->autoFraction[i] * 100, 1)));
  });
}

void MainWindow::scopeToViews(QAction* action) {
  // Pose keys act while the 3D or the 2D view has the focus (click into one): bare letters and
  // arrows must stay with the tables, the browser and the number fields everywhere else.
  action->setShortcutContext(Qt::WidgetWithChildrenShortcut);
  cloudView_->addAction(action);
  imageView_->addAction(action);
}

void MainWindow::buildPoseMenu() {
  QMenu* menu = menuBar()->addMenu("&Pose");
  menu->setObjectName("menuPose");
  // Keys: arrows move in the image plane, T/G toward/away from the camera; W/X, A/D and J/K turn
  // about the camera's x, y and z axes. Shift = 10x, Ctrl = 0.1x. Letters whose Shift and Ctrl
  // combinations are taken (layers, Save, Quit, ...) are avoided.
  struct Nudge {
    const char* name;
    const char* text;
    int key;
    Eigen::Vector3d move, turn;  // unit steps: 1 mm, 1 degree
  };
  const Eigen::Vector3d X = Eigen::Vector3d::UnitX(), Y = Eigen::Vector3d::UnitY(),
                        Z = Eigen::Vector3d::UnitZ(), O = Eigen::Vector3d::Zero();
  const Nudge nudges[] = {
      {"Left", "Move &left", Qt::Key_Left, -X, O},
      {"Right", "Move &right", Qt::Key_Right, X, O},
      {"Up", "Move &up", Qt::Key_Up, -Y, O},
      {"Down", "Move &down", Qt::Key_Down, Y, O},
      {"Toward", "Move &toward the camera", Qt::Key_T, -Z, O},
      {"Away", "Move &away from the camera", Qt::Key_G, Z, O},
      {"TiltUp", "Tilt (about x) +", Qt::Key_W, O, X},
      {"TiltDown", "Tilt (about x) −", Qt::Key_X, O, -X},
      {"TurnLeft", "Turn (about y) −", Qt::Key_A, O, -Y},
      {"TurnRight", "Turn (about y) +", Qt::Key_D, O, Y},
      {"RollLeft", "Roll (about z) −", Qt::Key_J, O, -Z},
      {"RollRight", "Roll (about z) +", Qt::Key_K, O, Z},
  };
  const std::pair<Qt::KeyboardModifiers, double> scales[] = {
      {Qt::NoModifier, 1.0}, {Qt::ShiftModifier, 10.0}, {Qt::ControlModifier, 0.1}};
  for (const Nudge& n : nudges) {
    for (const auto& [mods, scale] : scales) {
      auto* a = new QAction(QString(n.text) + (scale == 1.0 ? ""
                                               : scale > 1  ? " ×10"
                                                            : " ×0.1"),
                            this);
      a->setObjectName(QString("actionNudge%1%2")
                           .arg(n.name)
                           .arg(scale == 1.0 ? ""
                                : scale > 1  ? "Coarse"
                                             : "Fine"));
      a->setShortcut(QKeySequence(int(mods) | n.key));
      scopeToViews(a);
      const Eigen::Vector3d move = n.move * (kNudgeMetres * scale);
      const Eigen::Vector3d turn = n.turn * (kNudgeRadians * scale);
      connect(a, &QAction::triggered, this, [this, move, turn] { nudgeSelected(move, turn); });
      // The 1x steps are listed; the others work from the keyboard without crowding the menu.
      if (scale == 1.0) menu->addAction(a);
    }
  }
  menu->addSeparator();
  menu->addAction("Nudges: Shift = ×10, Ctrl = ×0.1")->setEnabled(false);
  align_->addActions(menu);

  connect(properties_, &PropertiesPanel::poseEntered, this,
          [this](const Eigen::Isometry3d& pose) { setSelectedPose(pose, "typed"); });

  // The 3D gizmo: dragging previews live; releasing is one edit (Escape cancels in the view).
  auto* gizmo = new QAction("Pose &handles in the 3D view", this);
  menu->addAction(gizmo);
  gizmo->setObjectName("actionPoseGizmo");
  gizmo->setCheckable(true);
  gizmo->setChecked(gizmoEnabled_);
  gizmo->setShortcut(Qt::Key_E);
  scopeToViews(gizmo);
  connect(gizmo, &QAction::toggled, this, [this](bool on) {
    gizmoEnabled_ = on;
    updatePoseGizmo();
  });
  connect(cloudView_, &CloudView::poseDragged, this, &MainWindow::previewPose);
  connect(cloudView_, &CloudView::poseDragFinished, this,
          [this](const Eigen::Isometry3d& start, const Eigen::Isometry3d& end) {
            previewPose_.reset();
            if (!end.isApprox(start, 1e-12)) {
              setSelectedPose(end, "dragged");
            } else if (bundle_) {
              imageView_->setBundle(bundle_, bundle_->hypothesisMasks);  // undo the preview
              selectInstance(selectedInstance_);
            }
          });
}

}  // namespace gts::ui
