// ImageView painting: one scaled image (the composite of the raster layers) and ready-made
// paths, so a paint costs a few milliseconds whatever the zoom.
#include <QPaintEvent>
#include <QPainter>
#include <algorithm>
#include <cmath>
#include <vector>

#include "gts/ui/image_view.h"
#include "gts/ui/object_palette.h"
#include "image_view_overlays.h"
#include "label_text.h"
#include "number_text.h"

namespace gts::ui {

namespace {

QPen cosmeticPen(const QColor& c, double width, Qt::PenStyle style = Qt::SolidLine) {
  // Cosmetic: the width is in screen pixels whatever the zoom, so outlines stay thin and crisp.
  QPen pen(c, width, style, Qt::RoundCap, Qt::RoundJoin);
  pen.setCosmetic(true);
  return pen;
}

QColor withAlpha(QColor c, int alpha) {
  c.setAlpha(alpha);
  return c;
}

QSizeF tagSize(const QFontMetrics& fm, const QStringList& lines, bool accent) {
  int w = 0;
  for (const QString& l : lines)
    w = std::max(w, fm.horizontalAdvance(l));
  return QSizeF(w + 6 + (accent ? 5 : 0), lines.size() * fm.height() + 6);
}

// A text block on a dark backing with a strip of `accent` (when valid) down its left side.
void drawTagIn(QPainter& p, const QRectF& r, const QStringList& lines, const QColor& accent,
               bool emphasised) {
  const QFontMetrics fm = p.fontMetrics();
  const int pad = 3, swatch = accent.isValid() ? 5 : 0;
  p.setPen(emphasised ? cosmeticPen(accent, 1.5) : Qt::NoPen);
  p.setBrush(QColor(15, 15, 15, 190));
  p.drawRoundedRect(r, 3, 3);
  if (swatch) p.fillRect(QRectF(r.left(), r.top(), 3, r.height()), accent);
  p.setPen(QColor(245, 245, 245));
  double y = r.top() + pad + fm.ascent();
  for (const QString& l : lines) {
    p.drawText(QPointF(r.left() + pad + swatch, y), l);
    y += fm.height();
  }
}

// Greedy label placement: the first candidate that overlaps no tag placed so far, else the
// first one moved up past whatever it overlaps, so tags of stacked objects do not cover each
// other while there is room.
QRectF placeTag(const std::vector<QRectF>& candidates, const std::vector<QRectF>& placed,
                const QRect& bounds) {
  auto freeOf = [&](const QRectF& r) {
    for (const QRectF& q : placed)
      if (q.intersects(r)) return false;
    return true;
  };
  for (const QRectF& c : candidates) {
    const QRectF r = detail::keptInside(c, bounds);
    if (freeOf(r)) return r;
  }
  QRectF r = detail::keptInside(candidates.front(), bounds);
  for (int step = 0; step < 12; ++step) {
    double top = r.top();
    for (const QRectF& q : placed)
      if (q.intersects(r)) top = std::min(top, q.top() - r.height() - 1);
    if (top == r.top() || top < bounds.top()) break;
    r.moveTop(top);
  }
  return r;
}

}  // namespace

void ImageView::setPlaceholderText(const QString& text) {
  placeholder_ = text;
  update();
}

void ImageView::paintEvent(QPaintEvent*) {
  QPainter p(this);
  paintView(p, rect());
  paintMarkers(p);
  if (hoverPixel_.x() >= 0 && !pressed_) paintHoverBox(p);
}

void ImageView::setMarkers(std::vector<Marker> markers) {
  markers_ = std::move(markers);
  update();
}

void ImageView::paintMarkers(QPainter& p) const {
  p.save();
  p.setRenderHint(QPainter::Antialiasing);
  for (std::size_t i = 1; i < markers_.size(); ++i) {
    if (!markers_[i].linked) continue;
    const QPointF a = imageToWidget(markers_[i - 1].image), b = imageToWidget(markers_[i].image);
    for (const auto& [colour, width] :
         {std::pair(QColor(0, 0, 0), 3.0), std::pair(QColor(255, 235, 60), 1.5)}) {
      p.setPen(QPen(colour, width, Qt::DashLine));
      p.drawLine(a, b);
    }
  }
  for (const Marker& m : markers_) {
    const QPointF c = imageToWidget(m.image);
    // Yellow over a black outline: visible on any image.
    for (const auto& [colour, width] :
         {std::pair(QColor(0, 0, 0), 4.0), std::pair(QColor(255, 235, 60), 2.0)}) {
      p.setPen(QPen(colour, width));
      if (m.onModel) {
        p.drawEllipse(c, 6.0, 6.0);
      } else {
        p.drawLine(c + QPointF(-7, -7), c + QPointF(7, 7));
        p.drawLine(c + QPointF(-7, 7), c + QPointF(7, -7));
      }
    }
    // On a dark plate, so it reads over the overlays' own labels.
    const QRectF box = QRectF(p.fontMetrics().boundingRect(m.text).adjusted(-3, -1, 3, 1))
                           .translated(c + QPointF(10, -10));
    p.fillRect(box, QColor(0, 0, 0, 190));
    p.setPen(QColor(255, 235, 60));
    p.drawText(c + QPointF(10, -10), m.text);
  }
  p.restore();
}

QImage ImageView::renderToImage(QSize size) {
  QImage img(size, QImage::Format_RGB32);
  if (size.isEmpty()) return img;
  const double zoom = zoom_;
  const QPointF offset = offset_;
  const QSize s = imageSize();
  if (!s.isEmpty()) {
    zoom_ = std::min(double(size.width()) / s.width(), double(size.height()) / s.height());
    offset_ =
        QPointF((size.width() - s.width() * zoom_) / 2, (size.height() - s.height() * zoom_) / 2);
  }
  {
    QPainter p(&img);
    p.setFont(font());
    paintView(p, QRect(QPoint(), size));
  }
  zoom_ = zoom;
  offset_ = offset;
  return img;
}

void ImageView::paintView(QPainter& p, const QRect& target) {
  p.fillRect(target, QColor(30, 30, 32));
  const QImage& image = overlays_->composite;
  if (image.isNull()) {
    p.setPen(placeholder_.isEmpty() ? QColor(150, 150, 150) : QColor(235, 235, 235));
    p.drawText(target.adjusted(24, 24, -24, -24), Qt::AlignCenter | Qt::TextWordWrap,
               placeholder_.isEmpty() ? tr("No view") : placeholder_);
    return;
  }
  // Only the part of the image that is on screen is scaled: deep in a zoom, scaling the whole
  // image would cost far more than the pixels shown.
  const QRectF shown(widgetToImage(target.topLeft()),
                     widgetToImage(QPointF(target.right() + 1, target.bottom() + 1)));
  const QRect src = shown.toAlignedRect() & image.rect();
  if (!src.isEmpty()) {
    const QRectF dst(imageToWidget(src.topLeft()),
                     imageToWidget(QPointF(src.x() + src.width(), src.y() + src.height())));
    // Nearest neighbour from 1:1 up, so individual pixels can be inspected.
    p.setRenderHint(QPainter::SmoothPixmapTransform, zoom_ < 1.0);
    p.drawImage(dst, image, src);
  }

  p.save();
  p.setRenderHint(QPainter::Antialiasing, true);
  p.setTransform(QTransform(zoom_, 0, 0, zoom_, offset_.x(), offset_.y()));
  p.setBrush(Qt::NoBrush);
  if (layerVisible(ImageLayer::Clusters)) paintClusters(p);
  // Hypotheses first, wider, so a true positive shows as a double line around its object.
  if (layerVisible(ImageLayer::Hypotheses)) paintHypotheses(p);
  paintInstances(p);
  paintCandidate(p);
  p.restore();

  p.setRenderHint(QPainter::Antialiasing, true);
  QFont f = font();
  f.setPointSizeF(f.pointSizeF() * 0.9);
  p.setFont(f);
  paintLabels(p);
  paintLegends(p);
}

void ImageView::paintHypotheses(QPainter& p) const {
  const auto& hyps = overlays_->hypotheses;
  for (int k = 0; k < static_cast<int>(hyps.size()); ++k) {
    const detail::HypothesisDrawing& h = hyps[k];
    if (h.contour.isEmpty()) continue;
    const bool selected = k == selectedHypothesis_;
    // Declared ones solid; those below the threshold dimmed and dashed.
    QColor c = h.declared ? h.color : withAlpha(h.color, 150);
    if (selected) {
      c = c.lighter(125);
      c.setAlpha(255);
      p.setPen(cosmeticPen(QColor(0, 0, 0, 170), 6.0));
      p.drawPath(h.contour);
    }
    p.setPen(cosmeticPen(c, selected ? 4.0 : 3.0, h.declared ? Qt::SolidLine : Qt::DashLine));
    p.drawPath(h.contour);
  }
  // Missed ground truth goes with the detector's layer: it is a fact about the detections.
  const double pad = 4.0 / zoom_;
  for (const detail::InstanceOverlay& o : overlays_->instances) {
    if (!o.missed) continue;
    p.setPen(cosmeticPen(missedColor(), 3.5));
    if (!o.box.isNull())
      p.drawRect(o.box.adjusted(-pad, -pad, pad, pad));
    else if (o.hasAnchor)
      p.drawEllipse(o.anchor, 3 * pad, 3 * pad);
  }
}

void ImageView::paintInstances(QPainter& p) const {
  const auto& inst = overlays_->instances;
  const bool contours = layerVisible(ImageLayer::Contours);
  const bool boxes = layerVisible(ImageLayer::Boxes);
  for (int i = 0; i < static_cast<int>(inst.size()); ++i) {
    const detail::InstanceOverlay& o = inst[i];
    const bool selected = i == selectedInstance_;
    const Qt::PenStyle style = o.fullyOccluded ? Qt::DashLine : Qt::SolidLine;
    const QColor c = selected ? o.color.lighter(135) : o.color;
    if (boxes && !o.box.isNull()) {
      p.setPen(cosmeticPen(withAlpha(c, selected ? 255 : 190), selected ? 2.0 : 1.0, style));
      p.drawRect(o.box);
    }
    if (contours && !o.contour.isEmpty()) {
      if (selected) {
        // A dark halo under a brighter, thicker line reads on light and dark images alike.
        p.setPen(cosmeticPen(QColor(0, 0, 0, 180), 5.5, style));
        p.drawPath(o.contour);
      }
      p.setPen(cosmeticPen(c, selected ? 3.0 : 1.6, style));
      p.drawPath(o.contour);
    }
    if (contours && o.hasAnchor) {
      const double r = (selected ? 9.0 : 6.0) / zoom_;
      p.setPen(cosmeticPen(c, selected ? 3.0 : 2.0));
      p.drawLine(o.anchor - QPointF(r, r), o.anchor + QPointF(r, r));
      p.drawLine(o.anchor - QPointF(r, -r), o.anchor + QPointF(r, -r));
    }
  }
}

void ImageView::paintLabels(QPainter& p) const {
  const QRect bounds = p.viewport();
  const bool labels = layerVisible(ImageLayer::Labels);
  const bool hypotheses = layerVisible(ImageLayer::Hypotheses);
  const QFontMetrics fm = p.fontMetrics();
  const auto& inst = overlays_->instances;
  std::vector<QRectF> placed;
  labelTags_.clear();

  // The widget rectangle of an instance's box (or its marker), null when off screen: tags are
  // kept inside the view, so those of objects panned out of it are left out.
  auto onScreen = [&](int i) {
    const detail::InstanceOverlay& o = inst[i];
    if (o.box.isNull() && !o.hasAnchor) return QRectF();
    const QRectF r =
        o.box.isNull() ? QRectF(imageToWidget(o.anchor) - QPointF(6, 6), QSizeF(12, 12))
                       : QRectF(imageToWidget(o.box.topLeft()), imageToWidget(o.box.bottomRight()));
    return r.intersects(bounds) ? r : QRectF();
  };

  // Missed marks first: they are small and belong exactly at their box's corner.
  if (hypotheses) {
    const QString t = tr("missed");
    for (int i = 0; i < static_cast<int>(inst.size()); ++i) {
      const QRectF box = onScreen(i);
      if (!inst[i].missed || box.isNull()) continue;
      const QRectF r(box.bottomLeft() + QPointF(-4, 5),
                     QSizeF(fm.horizontalAdvance(t) + 8, fm.height()));
      p.setPen(Qt::NoPen);
      p.setBrush(missedColor());
      p.drawRoundedRect(r, 2, 2);
      p.setPen(Qt::black);
      p.drawText(r, Qt::AlignCenter, t);
      placed.push_back(r);
    }
  }

  // Hypotheses are many and overlap their objects: only the selected one is labelled.
  if (hypotheses && selectedHypothesis_ >= 0) {
    const detail::HypothesisDrawing& h = overlays_->hypotheses[selectedHypothesis_];
    if (!h.box.isNull()) {
      const QRectF box(imageToWidget(h.box.topLeft()), imageToWidget(h.box.bottomRight()));
      const QSizeF size = tagSize(fm, {h.title}, true);
      const QRectF r = placeTag({QRectF(box.bottomLeft() + QPointF(0, 4), size),
                                 QRectF(box.topLeft() - QPointF(0, size.height() + 4), size)},
                                placed, bounds);
      drawTagIn(p, r, {h.title}, h.color, true);
      placed.push_back(r);
    }
  }
  if (!labels) return;

  // The selected instance first, so it gets the best place; it alone gets the full two lines.
  std::vector<int> order;
  if (selectedInstance_ >= 0) order.push_back(selectedInstance_);
  for (int i = 0; i < static_cast<int>(inst.size()); ++i)
    if (i != selectedInstance_) order.push_back(i);
  const QTransform toImage = QTransform(zoom_, 0, 0, zoom_, offset_.x(), offset_.y()).inverted();
  std::vector<int> shown;
  std::vector<QStringList> texts;
  std::vector<detail::LabelRequest> requests;
  for (int i : order) {
    const QRectF box = onScreen(i);
    const detail::InstanceOverlay& o = inst[i];
    if (box.isNull() || !o.labelAnchor) continue;
    const QStringList lines =
        i == selectedInstance_ ? QStringList{o.title, o.detail} : QStringList{o.brief};
    detail::LabelRequest q;
    q.anchor = imageToWidget(*o.labelAnchor);
    q.size = tagSize(fm, lines, true);
    q.reach = std::hypot(box.width(), box.height());
    if (o.box.isNull()) q.minDistance = 12;  // clear of the marker of an instance without mesh
    q.object = i;
    const auto previous = tagOffsets_.find(i);
    if (previous != tagOffsets_.end() && previous->second.objectId == o.objectId)
      q.previousOffset = previous->second.offset;
    shown.push_back(i);
    texts.push_back(lines);
    requests.push_back(q);
  }
  const std::vector<detail::LabelPlacement> tags =
      detail::layoutLabels(requests, overlays_->labelCover, toImage, bounds, placed);
  for (std::size_t k = 0; k < tags.size(); ++k) {
    const int i = shown[k];
    const detail::LabelPlacement& t = tags[k];
    const QColor c = inst[i].color;
    if (t.leader) {
      // A thin line in the object's colour over a dark halo, and a dot where it meets the object.
      p.setPen(cosmeticPen(QColor(0, 0, 0, 170), 3.0));
      p.drawLine(t.leaderFrom, requests[k].anchor);
      p.setPen(cosmeticPen(c, 1.3));
      p.drawLine(t.leaderFrom, requests[k].anchor);
      p.setPen(cosmeticPen(QColor(0, 0, 0, 200), 1.0));
      p.setBrush(c);
      p.drawEllipse(requests[k].anchor, 2.5, 2.5);
    }
    drawTagIn(p, t.tag, texts[k], c, i == selectedInstance_);
    tagOffsets_[i] = {inst[i].objectId, t.tag.center() - requests[k].anchor};
    labelTags_.push_back({i, t.tag, requests[k].anchor, t.leader, t.overOwnPixels});
  }
}

QString ImageView::hoverText() const {
  const int u = hoverPixel_.x(), v = hoverPixel_.y();
  QStringList lines;
  QString first = QStringLiteral("(%1, %2)").arg(u).arg(v);
  const View* view = bundle_ ? bundle_->view.get() : nullptr;
  double observed = 0;
  if (view && !view->depth.empty() && view->depth.type() == CV_32F && v < view->depth.rows &&
      u < view->depth.cols) {
    const float d = view->depth.at<float>(v, u);
    if (d > 0 && std::isfinite(d)) observed = d;
    first +=
        observed > 0 ? QStringLiteral("  z %1 m").arg(decimalText(observed, 3)) : tr("  no depth");
  }
  lines << first;
  const int i = instanceAt(u, v);
  if (i >= 0)
    lines << overlays_->instances[i].title + QStringLiteral(" · ") +
                 labelText(view->instances[i].label);
  if (const ViewVisibility* vis = bundle_ ? bundle_->visibility.get() : nullptr) {
    const cv::Mat& r = vis->renderedDepth;
    if (observed > 0 && !r.empty() && r.type() == CV_32F && v < r.rows && u < r.cols &&
        r.at<float>(v, u) > 0)
      lines << tr("model − observed %1").arg(detail::lengthText(r.at<float>(v, u) - observed));
  }
  if (layerVisible(ImageLayer::Hypotheses)) {
    const std::vector<int> hyps = hypothesesAt(u, v);
    if (!hyps.empty()) {
      QString h = overlays_->hypotheses[hyps.front()].title;
      if (hyps.size() > 1) h += tr("  (+%1 more)").arg(hyps.size() - 1);
      lines << h;
    }
  }
  return lines.join(QLatin1Char('\n'));
}

void ImageView::paintHoverBox(QPainter& p) const {
  const QStringList lines = hoverText().split(QLatin1Char('\n'));
  const QFontMetrics fm = p.fontMetrics();
  int w = 0;
  for (const QString& l : lines)
    w = std::max(w, fm.horizontalAdvance(l));
  const QSizeF size(w + 10, lines.size() * fm.height() + 8);
  // Below-right of the cursor, flipped to the other side near the widget's edges.
  QPointF at = hoverWidget_ + QPointF(16, 18);
  if (at.x() + size.width() > width()) at.setX(hoverWidget_.x() - 12 - size.width());
  if (at.y() + size.height() > height()) at.setY(hoverWidget_.y() - 12 - size.height());
  drawTagIn(p, detail::keptInside(QRectF(at, size), rect()), lines, QColor(), false);
}

}  // namespace gts::ui
