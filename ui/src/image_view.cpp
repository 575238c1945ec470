// ImageView: the widget itself: bundle and layer state, zoom / pan, hover and click.
#include "gts/ui/image_view.h"

#include <QApplication>
#include <QKeyEvent>
#include <QMouseEvent>
#include <QPainter>
#include <QWheelEvent>
#include <algorithm>
#include <cmath>

#include "image_view_overlays.h"

namespace gts::ui {

namespace {

constexpr double kMinZoom = 0.02, kMaxZoom = 64.0;
// Wheel zoom per notch: 8 notches double-and-a-bit, fine enough to aim, quick enough to travel.
constexpr double kWheelStep = 1.25;
// How far (widget pixels) the image may be panned out: this much of it always stays in view.
constexpr double kKeepVisible = 40.0;

int layerIndex(ImageLayer layer) { return static_cast<int>(layer); }

bool cvMatFits(const cv::Mat& m, int type, QSize size) {
  return !m.empty() && m.type() == type && m.cols == size.width() && m.rows == size.height();
}

}  // namespace

ImageView::ImageView(QWidget* parent)
    : QWidget(parent), overlays_(std::make_unique<detail::ImageOverlays>()) {
  layers_.fill(true);
  layers_[layerIndex(ImageLayer::Residual)] = false;
  setMouseTracking(true);
  setFocusPolicy(Qt::StrongFocus);
  // paintView() fills every pixel, so Qt need not clear the background first.
  setAttribute(Qt::WA_OpaquePaintEvent);
}

ImageView::~ImageView() = default;

const std::vector<cv::Mat>& ImageView::hypothesisMasks() const {
  return overlays_->hypothesisMasks;
}

QSize ImageView::imageSize() const { return overlays_->base.size(); }

void ImageView::setBundle(std::shared_ptr<const ViewBundle> bundle,
                          std::vector<cv::Mat> hypothesisMasks) {
  const QSize oldSize = imageSize();
  bundle_ = std::move(bundle);
  auto o = std::make_unique<detail::ImageOverlays>();
  if (bundle_ && bundle_->view) {
    o->base = detail::makeBaseImage(*bundle_->view);
    const QSize size = o->base.size();
    if (hypothesisMasks.size() != bundle_->hypotheses.size())
      hypothesisMasks = computeHypothesisMasks(*bundle_);
    o->hypothesisMasks = std::move(hypothesisMasks);
    o->fill = detail::makeFillImage(*bundle_, size);
    o->residual = detail::makeResidualImage(*bundle_, size, residualRange_);
    o->instances = detail::makeInstanceOverlays(*bundle_, size, objectNames_);
    o->hypotheses = detail::makeHypothesisDrawings(*bundle_, size, o->hypothesisMasks, objectNames_);
  }
  overlays_ = std::move(o);
  selectedInstance_ = selectedHypothesis_ = -1;
  lastClickPixel_ = QPoint(-1, -1);
  lastClickedInstance_ = lastClickedHypothesis_ = -1;
  rebuildComposite();
  if (fitted_ || imageSize() != oldSize)
    fitToWindow();
  else
    update();
  // The cursor may rest on the image while views change: report what is now under it.
  if (hoverPixel_.x() >= 0) {
    hoverPixel_ = QPoint(-1, -1);
    updateHover(hoverWidget_);
  }
}

void ImageView::setObjectNames(std::map<int, QString> names) {
  objectNames_ = std::move(names);
  if (!bundle_ || !bundle_->view) return;
  const QSize size = imageSize();
  overlays_->instances = detail::makeInstanceOverlays(*bundle_, size, objectNames_);
  overlays_->hypotheses =
      detail::makeHypothesisDrawings(*bundle_, size, overlays_->hypothesisMasks, objectNames_);
  update();
}

void ImageView::setLayerVisible(ImageLayer layer, bool visible) {
  bool& on = layers_[layerIndex(layer)];
  if (on == visible) return;
  on = visible;
  // Only the raster layers live in the composite; the vector layers are just skipped in paint.
  if (layer == ImageLayer::VisibleParts || layer == ImageLayer::Residual) rebuildComposite();
  update();
}

bool ImageView::layerVisible(ImageLayer layer) const { return layers_[layerIndex(layer)]; }

void ImageView::setResidualRange(double metres) {
  if (!(metres > 0) || metres == residualRange_) return;
  residualRange_ = metres;
  rebuildResidual();
}

void ImageView::rebuildResidual() {
  if (bundle_ && bundle_->view)
    overlays_->residual = detail::makeResidualImage(*bundle_, imageSize(), residualRange_);
  rebuildComposite();
  update();
}

void ImageView::rebuildComposite() {
  detail::ImageOverlays& o = *overlays_;
  const bool fill = layerVisible(ImageLayer::VisibleParts) && !o.fill.isNull();
  const bool residual = layerVisible(ImageLayer::Residual) && !o.residual.isNull();
  if (!fill && !residual) {
    o.composite = o.base;  // implicitly shared, no copy
    return;
  }
  o.composite = o.base.copy();
  QPainter p(&o.composite);
  if (fill) p.drawImage(0, 0, o.fill);
  // The residual goes on top: when asked for, it is the thing to read.
  if (residual) p.drawImage(0, 0, o.residual);
}

void ImageView::setSelectedInstance(int index) {
  const int n = static_cast<int>(overlays_->instances.size());
  if (index < 0 || index >= n) index = -1;
  if (index == selectedInstance_) return;
  selectedInstance_ = index;
  update();
}

void ImageView::setSelectedHypothesis(int index) {
  const int n = static_cast<int>(overlays_->hypotheses.size());
  if (index < 0 || index >= n) index = -1;
  if (index == selectedHypothesis_) return;
  selectedHypothesis_ = index;
  update();
}

// ---- view transform ----

QPointF ImageView::imageToWidget(QPointF p) const { return offset_ + zoom_ * p; }

QPointF ImageView::widgetToImage(QPointF w) const { return (w - offset_) / zoom_; }

QPoint ImageView::pixelAt(QPointF widgetPoint) const {
  const QPointF p = widgetToImage(widgetPoint);
  const int u = static_cast<int>(std::floor(p.x())), v = static_cast<int>(std::floor(p.y()));
  const QSize s = imageSize();
  if (u < 0 || v < 0 || u >= s.width() || v >= s.height()) return QPoint(-1, -1);
  return QPoint(u, v);
}

void ImageView::fitToWindow() {
  const QSize s = imageSize();
  const double old = zoom_;
  if (s.isEmpty() || width() <= 0 || height() <= 0) {
    zoom_ = 1.0;
    offset_ = QPointF();
  } else {
    zoom_ = std::min(double(width()) / s.width(), double(height()) / s.height());
    offset_ = QPointF((width() - s.width() * zoom_) / 2, (height() - s.height() * zoom_) / 2);
  }
  fitted_ = true;
  if (zoom_ != old) Q_EMIT zoomChanged(zoom_);
  update();
}

void ImageView::setZoom(double zoom, QPointF anchor) {
  zoom = std::clamp(zoom, kMinZoom, kMaxZoom);
  const QPointF fixed = widgetToImage(anchor);
  const double old = zoom_;
  zoom_ = zoom;
  offset_ = anchor - zoom_ * fixed;
  fitted_ = false;
  clampOffset();
  if (zoom_ != old) Q_EMIT zoomChanged(zoom_);
  update();
}

void ImageView::clampOffset() {
  const QSize s = imageSize();
  if (s.isEmpty()) return;
  const double w = s.width() * zoom_, h = s.height() * zoom_;
  const double keepX = std::min(kKeepVisible, w), keepY = std::min(kKeepVisible, h);
  offset_.setX(std::clamp(offset_.x(), keepX - w, std::max(keepX - w, width() - keepX)));
  offset_.setY(std::clamp(offset_.y(), keepY - h, std::max(keepY - h, height() - keepY)));
}

void ImageView::resizeEvent(QResizeEvent*) {
  if (fitted_)
    fitToWindow();
  else
    clampOffset();
}

// ---- picking ----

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
  const std::vector<int> inst = instancesAt(px.x(), px.y());
  const std::vector<int> hyps = layerVisible(ImageLayer::Hypotheses)
                                    ? hypothesesAt(px.x(), px.y())
                                    : std::vector<int>{};
  // Clicking again on the same spot steps to the next item stacked there.
  const bool sameSpot =
      lastClickPixel_.x() >= 0 && (px - lastClickPixel_).manhattanLength() <= 2;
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
    if (bundle_ && bundle_->view &&
        cvMatFits(bundle_->view->depth, CV_32F, imageSize())) {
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
  if (notches != 0) setZoom(zoom_ * std::pow(kWheelStep, notches), event->position());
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

void ImageView::leaveEvent(QEvent*) { clearHover(); }

void ImageView::keyPressEvent(QKeyEvent* event) {
  const QPointF centre(width() / 2.0, height() / 2.0);
  switch (event->key()) {
    case Qt::Key_Plus:
    case Qt::Key_Equal: setZoom(zoom_ * kWheelStep, centre); break;
    case Qt::Key_Minus: setZoom(zoom_ / kWheelStep, centre); break;
    case Qt::Key_0:
    case Qt::Key_Home: fitToWindow(); break;
    case Qt::Key_1: setZoom(1.0, centre); break;
    default: QWidget::keyPressEvent(event); return;
  }
  event->accept();
}

}  // namespace gts::ui
