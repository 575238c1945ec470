// View -> Measure distance (measure_controller.h).
#include "gts/ui/measure_controller.h"

#include <QAction>
#include <QMenu>
#include <cmath>

#include "gts/ui/cloud_view.h"
#include "gts/ui/image_view.h"
#include "gts/ui/view_bundle.h"
#include "gts/ui/window_context.h"
#include "number_text.h"

namespace gts::ui {

MeasureController::MeasureController(WindowContext& context, CloudView* cloud, ImageView* image,
                                     QObject* parent)
    : QObject(parent), context_(context), cloud_(cloud), image_(image) {
  connect(image_, &ImageView::pixelClicked, this, [this](int u, int v) {
    if (active_) pickPixel(u, v);
  });
  connect(cloud_, &CloudView::pointPicked, this, [this](const Eigen::Vector3d& p) {
    if (active_) pick(p);
  });
}

void MeasureController::addActions(QMenu* view) {
  action_ = view->addAction("&Measure distance");
  action_->setObjectName("actionMeasure");
  action_->setCheckable(true);
  action_->setShortcut(Qt::Key_M);
  action_->setToolTip("Click two observed points, in the image or on the 3D cloud");
  context_.scopeToViews(action_);  // a bare letter: only while a view has the focus
  connect(action_, &QAction::toggled, this, &MeasureController::setMeasuring);
}

void MeasureController::setMeasuring(bool on) {
  if (action_ && action_->isChecked() != on) {
    action_->setChecked(on);  // toggled() comes back here
    return;
  }
  if (on == active_) return;
  active_ = on;
  points_.clear();
  distance_.reset();
  showMarkers();
  context_.showStatus(on ? "Measuring: click two observed points, in the image or on the 3D "
                           "cloud (M ends)"
                         : QString(),
                      0);
  Q_EMIT measuringChanged(on);
}

void MeasureController::viewChanged() {
  if (points_.empty()) return;
  points_.clear();
  showMarkers();
}

bool MeasureController::pickPixel(int u, int v) {
  const auto bundle = context_.currentBundle();
  if (!bundle || !bundle->view) return false;
  const View& view = *bundle->view;
  if (u < 0 || v < 0 || u >= view.depth.cols || v >= view.depth.rows) return false;
  // The view's own cloud where it has one (a PCD's points are the sensor's), else the depth
  // back-projected through the intrinsics.
  if (!view.cloud.empty() && v < view.cloud.rows && u < view.cloud.cols) {
    const cv::Vec3f p = view.cloud.at<cv::Vec3f>(v, u);
    if (std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]) && p[2] > 0)
      return pick(Eigen::Vector3d(p[0], p[1], p[2]));
  }
  const float z = view.depth.at<float>(v, u);
  if (!(z > 0) || !std::isfinite(z)) {
    context_.showStatus(
        QString("Measuring: pixel (%1, %2) has no depth; pick another point").arg(u).arg(v), 0);
    return false;
  }
  return pick(view.intrinsics.backproject(u, v, z));
}

bool MeasureController::pick(const Eigen::Vector3d& point) {
  if (!active_ || !point.allFinite()) return false;
  if (points_.size() == 2) {  // a third click starts over
    points_.clear();
    distance_.reset();
  }
  points_.push_back(point);
  if (points_.size() == 2) {
    distance_ = (points_[1] - points_[0]).norm();
    const Eigen::Vector3d d = points_[1] - points_[0];
    context_.showStatus(QString("Distance %1 mm (Δx %2, Δy %3, Δz %4 mm)")
                            .arg(decimalText(*distance_ * 1e3, 1))
                            .arg(decimalText(d.x() * 1e3, 1))
                            .arg(decimalText(d.y() * 1e3, 1))
                            .arg(decimalText(d.z() * 1e3, 1)),
                        0);
    Q_EMIT measured(*distance_);
  } else {
    context_.showStatus("Measuring: now the second point", 0);
  }
  showMarkers();
  return true;
}

void MeasureController::showMarkers() {
  std::vector<ImageView::Marker> markers;
  const auto bundle = context_.currentBundle();
  if (bundle && bundle->view) {
    for (std::size_t i = 0; i < points_.size(); ++i) {
      const Eigen::Vector2d px = bundle->view->intrinsics.project(points_[i]);
      QString text = i == 0 ? "A" : "B";
      if (i == 1 && distance_) text += "  " + decimalText(*distance_ * 1e3, 1) + " mm";
      markers.push_back({QPointF(px.x(), px.y()), false, text, i == 1});
    }
  }
  image_->setMarkers(std::move(markers));
}

}  // namespace gts::ui
