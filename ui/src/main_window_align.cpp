// Main window: aligning the selected instance to the observed cloud. "Snap" refines its pose by
// point-to-plane ICP on a worker thread and reports the residual before and after; "Place by
// points" collects pairs of clicks in the image - a point of the model's rendered surface, then
// the observed point where it belongs - and fits a rigid pose to three or more pairs. Both land
// as one undoable pose edit (in every view of the scene, as any pose edit).
#include <QAction>
#include <QMenu>
#include <QStatusBar>
#include <cmath>

#include "gts/align/icp_snap.h"
#include "gts/align/point_pairs.h"
#include "gts/common/error.h"
#include "gts/dataset/dataset.h"
#include "gts/ui/image_view.h"
#include "gts/ui/main_window.h"
#include "gts/ui/properties_panel.h"
#include "gts/ui/view_bundle.h"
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

void MainWindow::snapSelected() {
  if (!selectedKey() || jobs_->running(JobKind::Snap)) return;
  const auto mesh = bundle_->meshes[selectedInstance_];
  if (!mesh) {
    reportError("Cannot snap: the object has no mesh");
    return;
  }
  const auto view = bundle_->view;
  const Eigen::Isometry3d start = selectedPose();
  const int scene = bundle_->sceneIndex, viewIndex = bundle_->viewIndex,
            instance = selectedInstance_;
  const JobPtr job =
      jobs_->start(JobKind::Snap, "Snapping the pose to the observed points (ICP)", false);
  if (!job) return;
  runJob<SnapResult>(
      this, jobs_, job,
      [view, mesh, start](Job&) {
        return std::make_shared<SnapResult>(snapPose(view->cloud, *mesh, start));
      },
      [this, scene, viewIndex, instance, start](const Outcome<SnapResult>& result) {
        if (!result.value) {
          reportError("Snap failed: " + result.error);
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
        properties_->setAlignmentText(text);
        // Applied only if the user is still on that instance, and only if ICP got somewhere.
        // ... and only if nothing moved the instance meanwhile (a nudge, an undo, a reload).
        const bool same = bundle_ && bundle_->sceneIndex == scene &&
                          bundle_->viewIndex == viewIndex && selectedInstance_ == instance &&
                          selectedKey() && selectedPose().isApprox(start, 1e-12);
        const bool moved = !r.pose.isApprox(start, 1e-12);
        if (same && moved && r.inliersAfter > 0)
          setSelectedPose(
              r.pose,
              QString("ICP snap, residual %1 → %2").arg(mm(r.residualBefore), mm(r.residualAfter)));
        statusBar()->showMessage(text.section('\n', 0, 0), 10000);
        Q_EMIT snapped(same && moved && r.inliersAfter > 0);
      });
}

void MainWindow::startPlacement() {
  if (!selectedKey() || !bundle_->visibility) return;
  placement_ = std::make_shared<Placement>();
  placement_->sceneIndex = bundle_->sceneIndex;
  placement_->viewIndex = bundle_->viewIndex;
  placement_->instance = selectedInstance_;
  imageView_->setMarkers({});
  setPlacementActive(true);
  statusBar()->showMessage(
      "Place by points: click a point on the model in the image, then the point where it "
      "belongs; three pairs or more, then Enter (Esc cancels)");
  properties_->setAlignmentText("Placement: 0 pairs");
}

void MainWindow::cancelPlacement() {
  if (!placement_) return;
  placement_.reset();
  setPlacementActive(false);
  imageView_->setMarkers({});
  properties_->setAlignmentText("Placement cancelled");
  statusBar()->clearMessage();
}

bool MainWindow::placementPick(int u, int v) {
  if (!placement_ || !bundle_ || bundle_->sceneIndex != placement_->sceneIndex ||
      bundle_->viewIndex != placement_->viewIndex)
    return false;
  const View& view = *bundle_->view;
  const GtInstance& g = view.instances[placement_->instance];
  const bool wantModel = placement_->model.size() == placement_->scene.size();
  std::optional<Eigen::Vector3d> p;
  if (wantModel) {
    // On the model: where this instance is the front-most rendered surface.
    const ViewVisibility& vis = *bundle_->visibility;
    if (vis.renderedId.at<int>(v, u) == placement_->instance)
      p = pointAt(view.intrinsics, u, v, vis.renderedDepth.at<float>(v, u));
    if (!p) {
      statusBar()->showMessage("That pixel is not on the selected model: click its surface", 6000);
      return true;
    }
    placement_->model.push_back(g.pose.inverse() * *p);
  } else {
    const cv::Vec3f c = view.cloud.at<cv::Vec3f>(v, u);
    if (std::isfinite(c[2]) && c[2] > 0) p = Eigen::Vector3d(c[0], c[1], c[2]);
    if (!p) {
      statusBar()->showMessage("No observed depth at that pixel: click another point", 6000);
      return true;
    }
    placement_->scene.push_back(*p);
  }
  const int pair = int(placement_->scene.size()) + (wantModel ? 1 : 0);
  placement_->markers.push_back({QPointF(u + 0.5, v + 0.5), wantModel, QString::number(pair)});
  imageView_->setMarkers(placement_->markers);
  const int pairs = int(placement_->scene.size());
  properties_->setAlignmentText(
      QString("Placement: %1 pairs%2").arg(pairs).arg(pairs >= 3 ? " — Enter applies" : ""));
  statusBar()->showMessage(wantModel ? "Now click where that point belongs"
                                     : "Next pair: a point on the model (or Enter to apply)");
  return true;
}

bool MainWindow::applyPlacement() {
  if (!placement_) return false;
  const int pairs = int(placement_->scene.size());
  if (pairs < 3 || selectedInstance_ != placement_->instance || !bundle_ ||
      bundle_->sceneIndex != placement_->sceneIndex ||
      bundle_->viewIndex != placement_->viewIndex) {
    statusBar()->showMessage(QString("Placement needs three pairs or more (%1 so far)").arg(pairs),
                             6000);
    return false;
  }
  std::vector<Eigen::Vector3d> model(placement_->model.begin(), placement_->model.begin() + pairs);
  PointPairFit fit;
  try {
    fit = fitPoseFromPointPairs(model, placement_->scene);
  } catch (const std::exception& e) {
    reportError("Cannot place the model: " + QString::fromUtf8(e.what()));
    return false;
  }
  placement_.reset();
  setPlacementActive(false);
  imageView_->setMarkers({});
  properties_->setAlignmentText(
      QString("Placed from %1 point pairs, RMS error %2").arg(pairs).arg(mm(fit.rmsError)));
  return setSelectedPose(fit.pose, QString("placed from %1 point pairs").arg(pairs));
}

void MainWindow::setPlacementActive(bool on) {
  // Enter and Esc belong to the focused widget (a pose field, a table editor) except while
  // point pairs are being picked.
  action("actionApplyPlacement")->setEnabled(on);
  action("actionCancelPlacement")->setEnabled(on);
}

void MainWindow::buildAlignActions(QMenu* menu) {
  connect(properties_, &PropertiesPanel::snapRequested, this, &MainWindow::snapSelected);
  connect(properties_, &PropertiesPanel::placeRequested, this, &MainWindow::startPlacement);
  connect(imageView_, &ImageView::pixelClicked, this,
          [this](int u, int v) { placementPick(u, v); });
  menu->addSeparator();
  auto* snap = new QAction("&Snap to the observed points (ICP)", this);
  menu->addAction(snap);
  snap->setObjectName("actionSnap");
  snap->setShortcut(Qt::Key_S);
  scopeToViews(snap);
  connect(snap, &QAction::triggered, this, &MainWindow::snapSelected);
  auto* place = new QAction("&Place by point pairs…", this);
  menu->addAction(place);
  place->setObjectName("actionPlace");
  place->setShortcut(Qt::Key_P);
  scopeToViews(place);
  connect(place, &QAction::triggered, this, &MainWindow::startPlacement);
  auto* apply = new QAction("Apply the placement", this);
  menu->addAction(apply);
  apply->setObjectName("actionApplyPlacement");
  apply->setShortcuts({Qt::Key_Return, Qt::Key_Enter});
  scopeToViews(apply);
  connect(apply, &QAction::triggered, this, &MainWindow::applyPlacement);
  auto* cancel = new QAction("Cancel the placement", this);
  menu->addAction(cancel);
  cancel->setObjectName("actionCancelPlacement");
  cancel->setShortcut(Qt::Key_Escape);
  scopeToViews(cancel);
  connect(cancel, &QAction::triggered, this, &MainWindow::cancelPlacement);
  apply->setEnabled(false);
  cancel->setEnabled(false);
}

}  // namespace gts::ui
