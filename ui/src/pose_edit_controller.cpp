// The Pose menu: nudges, typed poses and the live preview of a drag (pose_edit_controller.h).
#include "gts/ui/pose_edit_controller.h"

#include <QAction>
#include <QMenu>
#include <QTimer>
#include <cmath>

#include "gts/annotate/commands.h"
#include "gts/annotate/document.h"
#include "gts/annotate/history.h"
#include "gts/dataset/dataset.h"
#include "gts/ui/align_controller.h"
#include "gts/ui/cloud_view.h"
#include "gts/ui/image_view.h"
#include "gts/ui/navigation_controller.h"
#include "gts/ui/properties_panel.h"
#include "gts/ui/view_bundle.h"
#include "gts/ui/window_context.h"
#include "number_text.h"

namespace gts::ui {

namespace {
constexpr double kNudgeMetres = 0.001;          // 1 mm
constexpr double kNudgeRadians = M_PI / 180.0;  // 1 degree
}  // namespace

PoseEditController::PoseEditController(WindowContext& context,
                                       const NavigationController& navigation, CloudView* cloud,
                                       ImageView* image, PropertiesPanel* properties,
                                       QObject* parent)
    : QObject(parent),
      context_(context),
      navigation_(navigation),
      cloud_(cloud),
      image_(image),
      properties_(properties) {
  connect(properties_, &PropertiesPanel::poseEntered, this,
          [this](const Eigen::Isometry3d& pose) { setSelectedPose(pose, "typed"); });
  // The 3D handles: dragging previews live; releasing is one edit (Escape cancels in the view).
  connect(cloud_, &CloudView::poseDragged, this, &PoseEditController::previewPose);
  connect(cloud_, &CloudView::poseDragFinished, this,
          [this](const Eigen::Isometry3d& start, const Eigen::Isometry3d& end) {
            previewPose_.reset();
            const auto bundle = context_.currentBundle();
            if (!end.isApprox(start, 1e-12)) {
              setSelectedPose(end, "dragged");
            } else if (bundle) {
              image_->setBundle(bundle, bundle->hypothesisMasks);  // undo the preview
              context_.selectInstance(context_.selectedInstance());
            }
          });
}

Eigen::Vector3d PoseEditController::selectedCentre() const {
  // The pivot of rotations: the model's bounding-box centre, posed - turning an object about its
  // middle is what a user means; its model origin may lie anywhere.
  const auto& mesh = context_.currentBundle()->meshes[std::size_t(context_.selectedInstance())];
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  if (mesh && !mesh->empty()) centre = 0.5 * (mesh->minCorner() + mesh->maxCorner()).cast<double>();
  return context_.selectedPose() * centre;
}

bool PoseEditController::setSelectedPose(const Eigen::Isometry3d& pose, const QString& why) {
  return applySelectedPose(pose, why, false);
}

bool PoseEditController::applySelectedPose(const Eigen::Isometry3d& pose, const QString& why,
                                           bool mergeWithLast) {
  const auto key = context_.selectedKey();
  History* history = context_.history();
  if (!key || !history) return false;
  auto command = std::make_unique<SetPoseCommand>(*key, pose, why.toStdString());
  SetPoseCommand* raw = command.get();
  try {
    const bool done = mergeWithLast ? history->executeMerged(std::move(command))
                                    : history->execute(std::move(command));
    if (!done) return false;
  } catch (const std::exception& e) {
    context_.reportError("Cannot change the pose: " + QString::fromUtf8(e.what()));
    return false;
  }
  lastPoseCommand_ = raw;
  const int views = int(raw->affected().size());
  context_.showStatus(views > 1 ? QString("Pose changed in %1 views of the scene").arg(views)
                                : QString("Pose changed"),
                      4000);
  return true;
}

void PoseEditController::nudgeSelected(const Eigen::Vector3d& translation,
                                       const Eigen::Vector3d& rotation) {
  const auto key = context_.selectedKey();
  if (!key) return;
  const Eigen::Isometry3d pose = context_.selectedPose();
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
  const History* history = context_.history();
  const std::size_t top = history->index();
  const bool run = top > 0 && top == history->count() && history->command(top - 1) == lastNudge_ &&
                   lastNudgeKey_ == key && lastNudgeTime_.isValid() &&
                   lastNudgeTime_.elapsed() < nudgeRunMs_;
  if (applySelectedPose(delta * pose, "nudge", run)) {
    lastNudge_ = lastPoseCommand_;
    lastNudgeKey_ = key;
    lastNudgeTime_.restart();
  }
}

void PoseEditController::updateGizmo() {
  const auto bundle = context_.currentBundle();
  const auto dataset = context_.openDatasetPtr();
  const int selected = context_.selectedInstance();
  const bool show = gizmoEnabled_ && bundle && dataset && selected >= 0 &&
                    selected < int(bundle->meshes.size()) && bundle->meshes[std::size_t(selected)];
  if (!show) {
    if (cloud_->isPoseGizmoVisible()) cloud_->hidePoseGizmo();
    return;
  }
  const GtInstance& g = bundle->view->instances[std::size_t(selected)];
  const ObjectModel* m = dataset->model(g.objectId);
  const double size =
      m && m->diameter > 0 ? m->diameter : bundle->meshes[std::size_t(selected)]->diameter();
  cloud_->showPoseGizmo(g.pose, size);
}

void PoseEditController::previewPose(const Eigen::Isometry3d& pose) {
  // Mouse moves come faster than a preview is built: keep the newest pose and build once the
  // event loop is free again, so the preview never lags behind a queue of stale poses.
  previewPose_ = pose;
  const auto shown = context_.currentBundle();
  previewFor_ =
      shown ? std::make_tuple(shown->sceneIndex, shown->viewIndex, context_.selectedInstance())
            : std::make_tuple(-1, -1, -1);
  if (previewScheduled_) return;
  previewScheduled_ = true;
  QTimer::singleShot(0, this, [this] {
    previewScheduled_ = false;
    const auto bundle = context_.currentBundle();
    const int selected = context_.selectedInstance();
    const auto& builder = navigation_.builder();
    if (!previewPose_ || !bundle || selected < 0 || !builder) return;
    // A drag cancelled by a change of view or selection must not preview on the new one.
    if (previewFor_ != std::make_tuple(bundle->sceneIndex, bundle->viewIndex, selected)) return;
    const Eigen::Isometry3d pose = *previewPose_;
    previewPose_.reset();
    // The current view with the dragged pose: rendered visibility, residual and matches as they
    // would be, built here on the GUI thread (a few ms) and never cached.
    BundleBuilder::HypothesisInput input =
        navigation_.inputFor(bundle->sceneIndex, bundle->viewIndex);
    if (!input.instances || selected >= int(input.instances->size())) return;
    (*input.instances)[std::size_t(selected)].pose = pose;
    QElapsedTimer timer;
    timer.start();
    std::shared_ptr<const ViewBundle> preview;
    try {
      preview = builder->build(bundle->sceneIndex, bundle->viewIndex, input);
    } catch (const std::exception& e) {
      context_.showStatus("Preview failed: " + QString::fromUtf8(e.what()), 5000);
      return;
    }
    image_->setBundle(preview, preview->hypothesisMasks);
    image_->setSelectedInstance(selected);
    properties_->showInstance(preview, context_.openDatasetPtr().get(), selected);
    ++previewCount_;
    previewSeconds_ += timer.nsecsElapsed() / 1e9;
    const std::size_t i = std::size_t(selected);
    if (i < preview->autoFraction.size() && preview->autoFraction[i] >= 0)
      context_.showStatus(
          QString("Dragging: %1 % visible").arg(decimalText(preview->autoFraction[i] * 100, 1)));
  });
}

void PoseEditController::addActions(QMenu* menu, AlignController& align) {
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
      context_.scopeToViews(a);
      const Eigen::Vector3d move = n.move * (kNudgeMetres * scale);
      const Eigen::Vector3d turn = n.turn * (kNudgeRadians * scale);
      connect(a, &QAction::triggered, this, [this, move, turn] { nudgeSelected(move, turn); });
      // The 1x steps are listed; the others work from the keyboard without crowding the menu.
      if (scale == 1.0) menu->addAction(a);
    }
  }
  menu->addSeparator();
  menu->addAction("Nudges: Shift = ×10, Ctrl = ×0.1")->setEnabled(false);
  align.addActions(menu);

  auto* gizmo = new QAction("Pose &handles in the 3D view", this);
  menu->addAction(gizmo);
  gizmo->setObjectName("actionPoseGizmo");
  gizmo->setCheckable(true);
  gizmo->setChecked(gizmoEnabled_);
  gizmo->setShortcut(Qt::Key_E);
  context_.scopeToViews(gizmo);
  connect(gizmo, &QAction::toggled, this, [this](bool on) {
    gizmoEnabled_ = on;
    updateGizmo();
  });
}

}  // namespace gts::ui
