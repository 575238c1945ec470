#include "gts/ui/align_controller.h"

#include <QAction>
#include <QMenu>
#include <cmath>

#include "gts/align/icp_snap.h"
#include "gts/align/point_pairs.h"
#include "gts/common/error.h"
#include "gts/dataset/dataset.h"
#include "gts/ui/image_view.h"
#include "gts/ui/job_manager.h"
#include "gts/ui/properties_panel.h"
#include "gts/ui/view_bundle.h"
#include "gts/ui/window_context.h"
#include "number_text.h"
#include "run_in_background.h"

namespace gts::ui {

struct Placement {
  int sceneIndex = -1, viewIndex = -1, instance = -1;
  std::vector<Eigen::Vector3d> model, scene;  // model frame / camera frame, metres
  std::vector<ImageView::Marker> markers;
};

namespace {
QString mm(double metres) {
  return std::isfinite(metres) ? QString("%1 mm").arg(decimalText(metres * 1000.0, 2))
                               : QString("—");
}

// The rendered camera-frame point at pixel (u, v) from its z-depth, or nothing. Pixel (u, v)
// is where a ray through (u, v) lands (the renderer's and the sensor's convention).
std::optional<Eigen::Vector3d> pointAt(const CameraIntrinsics& k, int u, int v, double z) {
  if (!(z > 0) || !std::isfinite(z)) return std::nullopt;
  return k.backproject(u, v, z);
}
}  // namespace

AlignController::AlignController(WindowContext& context, ImageView* image,
                                 PropertiesPanel* properties, QObject* parent)
    : QObject(parent), context_(context), image_(image), properties_(properties) {
  connect(properties_, &PropertiesPanel::snapRequested, this, &AlignController::snapSelected);
  connect(properties_, &PropertiesPanel::placeRequested, this, &AlignController::startPlacement);
  connect(image_, &ImageView::pixelClicked, this, [this](int u, int v) { placementPick(u, v); });
}

void AlignController::snapSelected() {
  const auto bundle = context_.currentBundle();
  if (!context_.selectedKey() || context_.jobManager().running(JobKind::Snap)) return;
  const auto mesh = bundle->meshes[context_.selectedInstance()];
  if (!mesh) {
    context_.reportError("Cannot snap: the object has no mesh");
    return;
  }
  const auto view = bundle->view;
  const Eigen::Isometry3d start = context_.selectedPose();
  const int scene = bundle->sceneIndex, viewIndex = bundle->viewIndex,
            instance = context_.selectedInstance();
  const JobPtr job = context_.jobManager().start(
      JobKind::Snap, "Snapping the pose to the observed points (ICP)", false);
  if (!job) return;
  runJob<SnapResult>(
      this, &context_.jobManager(), job,
      [view, mesh, start](Job&) {
        return std::make_shared<SnapResult>(snapPose(view->cloud, *mesh, start));
      },
      [this, scene, viewIndex, instance, start](const Outcome<SnapResult>& result) {
        if (!result.value) {
          context_.reportError("Snap failed: " + result.error);
          Q_EMIT snapped(false);
          return;
        }
        const SnapResult& r = *result.value;
        QString text = QString("Snap: residual %1 → %2 (%3 → %4 inlier points, %5 iterations)")
                           .arg(mm(r.residualBefore), mm(r.residualAfter))
                           .arg(r.inliersBefore)
                           .arg(r.inliersAfter)
                           .arg(r.iterations);
        if (!r.converged) text += "\n" + QString::fromStdString(r.message);
        // Applied only if the user is still on that instance, and only if ICP got somewhere.
        // ... and only if nothing moved the instance meanwhile (a nudge, an undo, a reload).
        const auto now = context_.currentBundle();
        const bool same = now && now->sceneIndex == scene && now->viewIndex == viewIndex &&
                          context_.selectedInstance() == instance && context_.selectedKey() &&
                          context_.selectedPose().isApprox(start, 1e-12);
        const bool moved = !r.pose.isApprox(start, 1e-12);
        // ... and only if it fits better: a second snap must not make the fit worse.
        const bool better = improves(r);
        if (!better) text += "\nKept the pose: the snap would not improve the fit";
        properties_->setAlignmentText(text);
        if (same && moved && better)
          context_.setSelectedPose(
              r.pose,
              QString("ICP snap, residual %1 → %2").arg(mm(r.residualBefore), mm(r.residualAfter)));
        context_.showStatus(text.section('\n', 0, 0), 10000);
        Q_EMIT snapped(same && moved && better);
      });
}

void AlignController::startPlacement() {
  const auto bundle = context_.currentBundle();
  if (!context_.selectedKey() || !bundle->visibility) return;
  placement_ = std::make_shared<Placement>();
  placement_->sceneIndex = bundle->sceneIndex;
  placement_->viewIndex = bundle->viewIndex;
  placement_->instance = context_.selectedInstance();
  image_->setMarkers({});
  setPlacementActive(true);
  context_.showStatus(
      "Place by points: click a point on the model in the image, then the point where it "
      "belongs; three pairs or more, then Enter (Esc cancels)");
  properties_->setAlignmentText("Placement: 0 pairs");
}

void AlignController::cancelPlacement() {
  if (!placement_) return;
  placement_.reset();
  setPlacementActive(false);
  image_->setMarkers({});
  properties_->setAlignmentText("Placement cancelled");
  context_.showStatus(QString());
}

bool AlignController::placementPick(int u, int v) {
  const auto bundle = context_.currentBundle();
  if (!placement_ || !bundle || bundle->sceneIndex != placement_->sceneIndex ||
      bundle->viewIndex != placement_->viewIndex)
    return false;
  const View& view = *bundle->view;
  const GtInstance& g = view.instances[placement_->instance];
  const bool wantModel = placement_->model.size() == placement_->scene.size();
  std::optional<Eigen::Vector3d> p;
  if (wantModel) {
    // On the model: where this instance is the front-most rendered surface.
    const ViewVisibility& vis = *bundle->visibility;
    if (vis.renderedId.at<int>(v, u) == placement_->instance)
      p = pointAt(view.intrinsics, u, v, vis.renderedDepth.at<float>(v, u));
    if (!p) {
      context_.showStatus("That pixel is not on the selected model: click its surface", 6000);
      return true;
    }
    placement_->model.push_back(g.pose.inverse() * *p);
  } else {
    const cv::Vec3f c = view.cloud.at<cv::Vec3f>(v, u);
    if (std::isfinite(c[2]) && c[2] > 0) p = Eigen::Vector3d(c[0], c[1], c[2]);
    if (!p) {
      context_.showStatus("No observed depth at that pixel: click another point", 6000);
      return true;
    }
    placement_->scene.push_back(*p);
  }
  const int pair = int(placement_->scene.size()) + (wantModel ? 1 : 0);
  placement_->markers.push_back({QPointF(u + 0.5, v + 0.5), wantModel, QString::number(pair)});
  image_->setMarkers(placement_->markers);
  const int pairs = int(placement_->scene.size());
  properties_->setAlignmentText(
      QString("Placement: %1 pairs%2").arg(pairs).arg(pairs >= 3 ? " — Enter applies" : ""));
  context_.showStatus(wantModel ? "Now click where that point belongs"
                                : "Next pair: a point on the model (or Enter to apply)");
  return true;
}

bool AlignController::applyPlacement() {
  if (!placement_) return false;
  const int pairs = int(placement_->scene.size());
  const auto bundle = context_.currentBundle();
  if (pairs < 3 || context_.selectedInstance() != placement_->instance || !bundle ||
      bundle->sceneIndex != placement_->sceneIndex || bundle->viewIndex != placement_->viewIndex) {
    context_.showStatus(QString("Placement needs three pairs or more (%1 so far)").arg(pairs),
                        6000);
    return false;
  }
  std::vector<Eigen::Vector3d> model(placement_->model.begin(), placement_->model.begin() + pairs);
  PointPairFit fit;
  try {
    fit = fitPoseFromPointPairs(model, placement_->scene);
  } catch (const std::exception& e) {
    context_.reportError("Cannot place the model: " + QString::fromUtf8(e.what()));
    return false;
  }
  placement_.reset();
  setPlacementActive(false);
  image_->setMarkers({});
  properties_->setAlignmentText(
      QString("Placed from %1 point pairs, RMS error %2").arg(pairs).arg(mm(fit.rmsError)));
  return context_.setSelectedPose(fit.pose, QString("placed from %1 point pairs").arg(pairs));
}

void AlignController::setPlacementActive(bool on) {
  // Enter and Esc belong to the focused widget (a pose field, a table editor) except while
  // point pairs are being picked.
  apply_->setEnabled(on);
  cancel_->setEnabled(on);
  Q_EMIT placementActive(on);
}

void AlignController::addActions(QMenu* menu) {
  menu->addSeparator();
  // Each is a pose key: active while the 3D or the 2D view has the focus.
  auto add = [&](const char* name, const QString& text, const QList<QKeySequence>& keys,
                 auto slot) {
    auto* a = new QAction(text, this);
    menu->addAction(a);
    a->setObjectName(name);
    a->setShortcuts(keys);
    context_.scopeToViews(a);
    connect(a, &QAction::triggered, this, slot);
    return a;
  };
  add("actionSnap", "&Snap to the observed points (ICP)", {Qt::Key_S},
      &AlignController::snapSelected);
  add("actionPlace", "&Place by point pairs…", {Qt::Key_P}, &AlignController::startPlacement);
  apply_ = add("actionApplyPlacement", "Apply the placement", {Qt::Key_Return, Qt::Key_Enter},
               &AlignController::applyPlacement);
  cancel_ = add("actionCancelPlacement", "Cancel the placement", {Qt::Key_Escape},
                &AlignController::cancelPlacement);
  setPlacementActive(false);
}

}  // namespace gts::ui
