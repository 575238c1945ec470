// ImageView: the bundle, its layers and selections, and the view transform (zoom, pan, fit).
#include "gts/ui/image_view.h"

#include <QPainter>
#include <algorithm>
#include <cmath>

#include "image_view_overlays.h"

namespace gts::ui {

namespace {

constexpr double kMinZoom = 0.02, kMaxZoom = 64.0;
// How far (widget pixels) the image may be panned out: this much of it always stays in view.
constexpr double kKeepVisible = 40.0;

int layerIndex(ImageLayer layer) {
  return static_cast<int>(layer);
}

}  // namespace

ImageView::ImageView(QWidget* parent)
    : QWidget(parent), overlays_(std::make_unique<detail::ImageOverlays>()) {
  layers_.fill(true);
  layers_[layerIndex(ImageLayer::Residual)] = false;
  layers_[layerIndex(ImageLayer::Clusters)] = false;  // on demand: it covers the objects
  layers_[layerIndex(ImageLayer::SolutionResidual)] = false;
  setMouseTracking(true);
  setFocusPolicy(Qt::StrongFocus);
  // paintView() fills every pixel, so Qt need not clear the background first.
  setAttribute(Qt::WA_OpaquePaintEvent);
}

ImageView::~ImageView() = default;

const std::vector<cv::Mat>& ImageView::hypothesisMasks() const {
  return overlays_->hypothesisMasks;
}

QSize ImageView::imageSize() const {
  return overlays_->base.size();
}

void ImageView::setBundle(std::shared_ptr<const ViewBundle> bundle,
                          std::vector<cv::Mat> hypothesisMasks) {
  const QSize oldSize = imageSize();
  bundle_ = std::move(bundle);
  if (bundle_) placeholder_.clear();
  auto o = std::make_unique<detail::ImageOverlays>();
  if (bundle_ && bundle_->view) {
    o->base = detail::makeBaseImage(*bundle_->view);
    const QSize size = o->base.size();
    if (hypothesisMasks.size() != bundle_->hypotheses.size())
      hypothesisMasks = bundle_->hypothesisMasks.size() == bundle_->hypotheses.size()
                            ? bundle_->hypothesisMasks
                            : computeHypothesisMasks(*bundle_);
    o->hypothesisMasks = std::move(hypothesisMasks);
    o->fill = detail::makeFillImage(*bundle_, size);
    detail::makeResidualImages(*bundle_, size, residualRange_, *o);
    o->instances = detail::makeInstanceOverlays(*bundle_, size, objectNames_);
    o->labelCover = detail::makeLabelCover(*bundle_, size);
    o->hypotheses =
        detail::makeHypothesisDrawings(*bundle_, size, o->hypothesisMasks, objectNames_);
  }
  overlays_ = std::move(o);
  // Tags keep their places while the same view is shown again (after an edit, say); another
  // view starts afresh.
  const std::pair<int, int> shown =
      bundle_ ? std::pair(bundle_->sceneIndex, bundle_->viewIndex) : std::pair(-1, -1);
  if (shown != tagsView_ || !bundle_) tagOffsets_.clear();
  tagsView_ = shown;
  labelTags_.clear();
  rebuildClusters();
  setCandidate(nullptr);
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
  if (layer == ImageLayer::VisibleParts || layer == ImageLayer::Residual ||
      layer == ImageLayer::SolutionResidual)
    rebuildComposite();
  update();
}

bool ImageView::layerVisible(ImageLayer layer) const {
  return layers_[layerIndex(layer)];
}

void ImageView::setResidualRange(double metres) {
  if (!(metres > 0) || metres == residualRange_) return;
  residualRange_ = metres;
  rebuildResidual();
}

void ImageView::rebuildResidual() {
  if (bundle_ && bundle_->view)
    detail::makeResidualImages(*bundle_, imageSize(), residualRange_, *overlays_);
  rebuildComposite();
  update();
}

int ImageView::solutionResidualPixels() const {
  return overlays_->solutionResidualPixels;
}

void ImageView::rebuildComposite() {
  detail::ImageOverlays& o = *overlays_;
  const bool fill = layerVisible(ImageLayer::VisibleParts) && !o.fill.isNull();
  const bool residual = layerVisible(ImageLayer::Residual) && !o.residual.isNull();
  const bool solution = layerVisible(ImageLayer::SolutionResidual) && !o.solutionResidual.isNull();
  if (!fill && !residual && !solution) {
    o.composite = o.base;  // implicitly shared, no copy
    return;
  }
  o.composite = o.base.copy();
  QPainter p(&o.composite);
  if (fill) p.drawImage(0, 0, o.fill);
  // The residual goes on top: when asked for, it is the thing to read.
  if (residual) p.drawImage(0, 0, o.residual);
  if (solution) p.drawImage(0, 0, o.solutionResidual);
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

QPointF ImageView::imageToWidget(QPointF p) const {
  return offset_ + zoom_ * p;
}

QPointF ImageView::widgetToImage(QPointF w) const {
  return (w - offset_) / zoom_;
}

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

}  // namespace gts::ui
