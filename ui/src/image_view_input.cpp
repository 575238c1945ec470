// ImageView input: picking instances and hypotheses under a pixel, hover read-out, clicks,
// wheel zoom, drag pan and keys.
#include <QApplication>
#include <QKeyEvent>
#include <QMouseEvent>
#include <QWheelEvent>
#include <algorithm>
#include <cmath>

#include "gts/ui/image_view.h"
#include "image_view_overlays.h"

namespace gts::ui {

namespace {

// Wheel and key zoom step: 8 notches a bit under 6x, fine enough to aim, quick enough to travel.
constexpr double kZoomStep = 1.25;

bool cvMatFits(const cv::Mat& m, int type, QSize size) {
  return !m.empty() && m.type() == type && m.cols == size.width() && m.rows == size.height();
}

}  // namespace

int ImageView::instanceAt(int u, int v) const {
  const std::vector<int> all = instancesAt(u, v);
  return all.empty() ? -1 : all.front();
}

std::vector<int> ImageView::instancesAt(int u, int v) const {
  std::vector<int> out;
  const QSize s = imageSize();
  if (!bundle_ || u < 0 || v < 0 || u >= s.width() || v >= s.height()) return out;
  const int n = static_cast<int>(overlays_->instances.size());
  if (const ViewVisibility* vis = bundle_->visibility.get()) {
    if (cvMatFits(vis->renderedId, CV_32S, s)) {
      const int front = vis->renderedId.at<int>(v, u);
      if (front >= 0 && front < n) out.push_back(front);
    }
    // The others stacked behind, found through their own silhouettes.
    for (int i = 0; i < n && i < static_cast<int>(vis->instances.size()); ++i) {
      const cv::Mat& m = vis->instances[i].mask;
      if (detail::maskFits(m, s) && m.at<unsigned char>(v, u) &&
          std::find(out.begin(), out.end(), i) == out.end())
        out.push_back(i);
    }
  }
  // Instances without a silhouette are hit near their marker.
  const double radius = std::max(3.0, 8.0 / zoom_);
  for (int i = 0; i < n; ++i) {
    const detail::InstanceOverlay& o = overlays_->instances[i];
    if (o.hasAnchor && std::hypot(u + 0.5 - o.anchor.x(), v + 0.5 - o.anchor.y()) <= radius)
      out.push_back(i);
  }
  return out;
}

std::vector<int> ImageView::hypothesesAt(int u, int v) const {
  std::vector<int> out;
  const QSize s = imageSize();
  if (u < 0 || v < 0 || u >= s.width() || v >= s.height()) return out;
  const auto& masks = overlays_->hypothesisMasks;
  for (int k = 0; k < static_cast<int>(masks.size()); ++k)
    if (detail::maskFits(masks[k], s) && masks[k].at<unsigned char>(v, u)) out.push_back(k);
  // The smallest first: a small object inside a big one's outline stays clickable.
  std::stable_sort(out.begin(), out.end(), [&](int a, int b) {
    return overlays_->hypotheses[a].area < overlays_->hypotheses[b].area;
  });
  return out;
}

void ImageView::click(QPointF widgetPoint) {
  const QPoint px = pixelAt(widgetPoint);
  if (px.x() >= 0) Q_EMIT pixelClicked(px.x(), px.y());
  const std::vector<int> inst = instancesAt(px.x(), px.y());
  const std::vector<int> hyps =
      layerVisible(ImageLayer::Hypotheses) ? hypothesesAt(px.x(), px.y()) : std::vector<int>{};
  // Clicking again on the same spot steps to the next item stacked there.
  const bool sameSpot = lastClickPixel_.x() >= 0 && (px - lastClickPixel_).manhattanLength() <= 2;
  auto pick = [sameSpot](const std::vector<int>& items, int last) {
    auto it = std::find(items.begin(), items.end(), last);
    if (!sameSpot || it == items.end()) return items.front();
    ++it;
    return it == items.end() ? items.front() : *it;
  };
  lastClickPixel_ = px;
  if (inst.empty() && hyps.empty()) {
    lastClickedInstance_ = lastClickedHypothesis_ = -1;
    Q_EMIT backgroundClicked();
    return;
  }
  if (!inst.empty()) {
    lastClickedInstance_ = pick(inst, lastClickedInstance_);
    Q_EMIT instanceClicked(lastClickedInstance_);
  }
  if (!hyps.empty()) {
    lastClickedHypothesis_ = pick(hyps, lastClickedHypothesis_);
    Q_EMIT hypothesisClicked(lastClickedHypothesis_);
  }
}

// ---- hover ----

void ImageView::updateHover(QPointF widgetPoint) {
  hoverWidget_ = widgetPoint;
  const QPoint px = pixelAt(widgetPoint);
  if (px.x() < 0) {
    clearHover();
    return;
  }
  if (px != hoverPixel_) {
    hoverPixel_ = px;
    double depth = 0;
    if (bundle_ && bundle_->view && cvMatFits(bundle_->view->depth, CV_32F, imageSize())) {
      const float d = bundle_->view->depth.at<float>(px.y(), px.x());
      if (d > 0 && std::isfinite(d)) depth = d;
    }
    Q_EMIT hovered(px.x(), px.y(), depth, instanceAt(px.x(), px.y()));
  }
  update();  // the read-out follows the cursor
}

void ImageView::clearHover() {
  if (hoverPixel_.x() < 0) return;
  hoverPixel_ = QPoint(-1, -1);
  Q_EMIT left();
  update();
}

// ---- events ----

void ImageView::wheelEvent(QWheelEvent* event) {
  const double notches = event->angleDelta().y() / 120.0;
  if (notches != 0) setZoom(zoom_ * std::pow(kZoomStep, notches), event->position());
  event->accept();
}

void ImageView::mousePressEvent(QMouseEvent* event) {
  if (event->button() != Qt::LeftButton && event->button() != Qt::MiddleButton) {
    QWidget::mousePressEvent(event);
    return;
  }
  pressed_ = true;
  // The middle button only ever pans; the left one pans once it has moved a little.
  dragging_ = event->button() == Qt::MiddleButton;
  if (dragging_) setCursor(Qt::ClosedHandCursor);
  pressPos_ = lastDragPos_ = event->localPos();
  event->accept();
}

void ImageView::mouseMoveEvent(QMouseEvent* event) {
  const QPointF pos = event->localPos();
  if (pressed_) {
    if (!dragging_ && (pos - pressPos_).manhattanLength() >= QApplication::startDragDistance()) {
      dragging_ = true;
      setCursor(Qt::ClosedHandCursor);
    }
    if (dragging_) {
      offset_ += pos - lastDragPos_;
      lastDragPos_ = pos;
      fitted_ = false;
      clampOffset();
    }
  }
  updateHover(pos);
  event->accept();
}

void ImageView::mouseReleaseEvent(QMouseEvent* event) {
  if (!pressed_) {
    QWidget::mouseReleaseEvent(event);
    return;
  }
  if (!dragging_ && event->button() == Qt::LeftButton) click(event->localPos());
  pressed_ = dragging_ = false;
  unsetCursor();
  event->accept();
}

void ImageView::mouseDoubleClickEvent(QMouseEvent* event) {
  if (event->button() == Qt::LeftButton) {
    fitToWindow();
    event->accept();
  } else {
    QWidget::mouseDoubleClickEvent(event);
  }
}

void ImageView::leaveEvent(QEvent*) {
  clearHover();
}

void ImageView::keyPressEvent(QKeyEvent* event) {
  const QPointF centre(width() / 2.0, height() / 2.0);
  switch (event->key()) {
    case Qt::Key_Plus:
    case Qt::Key_Equal:
      setZoom(zoom_ * kZoomStep, centre);
      break;
    case Qt::Key_Minus:
      setZoom(zoom_ / kZoomStep, centre);
      break;
    case Qt::Key_0:
    case Qt::Key_Home:
      fitToWindow();
      break;
    case Qt::Key_1:
      setZoom(1.0, centre);
      break;
    default:
      QWidget::keyPressEvent(event);
      return;
  }
  event->accept();
}

}  // namespace gts::ui
