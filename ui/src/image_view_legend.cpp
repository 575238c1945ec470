// ImageView legends: a key to the fill styles (bottom left) and to the residual colours (bottom
// right), so the overlays can be read without knowing the conventions.
#include <QLinearGradient>
#include <QPainter>
#include <algorithm>

#include "gts/ui/image_view.h"
#include "image_view_overlays.h"

namespace gts::ui {

namespace {

const QColor kBacking(15, 15, 15, 200);
const QColor kText(240, 240, 240);

// A swatch of one fill style in a neutral colour, made with the same patterns as the layer.
QImage swatch(PixelClass style, QSize size) {
  QImage img(size, QImage::Format_ARGB32_Premultiplied);
  img.fill(Qt::transparent);
  const QColor c(235, 235, 235);
  auto rgba = [&](int alpha) { return qPremultiply(qRgba(c.red(), c.green(), c.blue(), alpha)); };
  for (int v = 0; v < size.height(); ++v) {
    QRgb* out = reinterpret_cast<QRgb*>(img.scanLine(v));
    for (int u = 0; u < size.width(); ++u) {
      switch (style) {
        case PixelClass::Visible:
          out[u] = rgba(detail::kTintAlpha);
          break;
        case PixelClass::NoDepth:
          out[u] = rgba(detail::noDepthDot(u, v) ? detail::kDotAlpha : detail::kFaintAlpha);
          break;
        default: {
          const bool byLabelled = style == PixelClass::OccludedByLabelled;
          out[u] = rgba(detail::occludedStripe(byLabelled, u, v) ? detail::kStripeAlpha
                                                                 : detail::kFaintAlpha);
        }
      }
    }
  }
  return img;
}

}  // namespace

void ImageView::paintLegends(QPainter& p) const {
  const QRect bounds = p.viewport();
  const QFontMetrics fm = p.fontMetrics();
  const int pad = 6;

  QRect fillKey;  // where the fill key went, so the residual key can avoid it
  const bool anySilhouette =
      std::any_of(overlays_->instances.begin(), overlays_->instances.end(),
                  [](const detail::InstanceOverlay& o) { return !o.contour.isEmpty(); });
  if (layerVisible(ImageLayer::VisibleParts) && anySilhouette) {
    const std::pair<PixelClass, QString> keys[] = {
        {PixelClass::Visible, tr("visible")},
        {PixelClass::OccludedByLabelled, tr("behind labelled")},
        {PixelClass::OccludedByUnlabelled, tr("behind clutter")},
        {PixelClass::NoDepth, tr("no depth")}};
    const QSize sw(16, fm.height() - 2);
    int w = pad;
    for (const auto& k : keys)
      w += sw.width() + 4 + fm.horizontalAdvance(k.second) + 10;
    const QRect box(bounds.left() + 8, bounds.bottom() - fm.height() - 2 * pad - 8, w,
                    fm.height() + 2 * pad);
    fillKey = box;
    p.setPen(Qt::NoPen);
    p.setBrush(kBacking);
    p.drawRoundedRect(box, 4, 4);
    int x = box.left() + pad;
    const int y = box.top() + pad;
    for (const auto& k : keys) {
      p.drawImage(QPoint(x, y + 1), swatch(k.first, sw));
      x += sw.width() + 4;
      p.setPen(kText);
      p.drawText(QPoint(x, y + fm.ascent()), k.second);
      x += fm.horizontalAdvance(k.second) + 10;
    }
  }

  // The verification's residual is drawn over the labels' one: its key when it is on.
  const bool solution = layerVisible(ImageLayer::SolutionResidual);
  if ((!layerVisible(ImageLayer::Residual) && !solution) || overlays_->composite.isNull()) return;
  if ((solution ? overlays_->solutionResidualPixels : overlays_->residualPixels) == 0) {
    // Say why nothing shows rather than leave the user wondering whether the layer is on.
    const QString t = solution ? tr("no verification residual: detect with the global verification")
                               : tr("no residual: needs rendered and observed depth");
    QRect box(bounds.right() - fm.horizontalAdvance(t) - 2 * pad - 8,
              bounds.bottom() - fm.height() - 2 * pad - 8, fm.horizontalAdvance(t) + 2 * pad,
              fm.height() + 2 * pad);
    if (box.intersects(fillKey)) box.moveBottom(fillKey.top() - 4);
    p.setPen(Qt::NoPen);
    p.setBrush(kBacking);
    p.drawRoundedRect(box, 4, 4);
    p.setPen(kText);
    p.drawText(box, Qt::AlignCenter, t);
    return;
  }
  const QString caption =
      solution ? tr("verified solution − observed depth") : tr("model − observed depth");
  const QString oneSided = tr("depth in only one of them");
  const int barW = std::max({170, fm.horizontalAdvance(caption) + 8,
                             solution ? fm.horizontalAdvance(oneSided) + 24 : 0}),
            barH = 10;
  const int extra = solution ? fm.height() + 2 : 0;  // the one-sided swatch's line
  QRect box(bounds.right() - barW - 2 * pad - 8,
            bounds.bottom() - barH - 2 * fm.height() - extra - 2 * pad - 10, barW + 2 * pad,
            barH + 2 * fm.height() + extra + 2 * pad + 2);
  // On a narrow view the two keys would collide: stack this one above the other.
  if (box.intersects(fillKey)) box.moveBottom(fillKey.top() - 4);
  p.setPen(Qt::NoPen);
  p.setBrush(kBacking);
  p.drawRoundedRect(box, 4, 4);
  p.setPen(kText);
  p.drawText(QRect(box.left() + pad, box.top() + pad, barW, fm.height()), Qt::AlignCenter, caption);
  const QRect bar(box.left() + pad, box.top() + pad + fm.height() + 1, barW, barH);
  QLinearGradient g(bar.topLeft(), bar.topRight());
  for (int k = 0; k <= 8; ++k)
    g.setColorAt(k / 8.0, detail::residualColor(k / 4.0 - 1.0));
  p.fillRect(bar, g);
  const QRect ticks(bar.left(), bar.bottom() + 2, barW, fm.height());
  const QString range = detail::lengthText(residualRange_);
  p.drawText(ticks, Qt::AlignLeft, QStringLiteral("−") + range);
  p.drawText(ticks, Qt::AlignHCenter, QStringLiteral("0"));
  p.drawText(ticks, Qt::AlignRight, QStringLiteral("+") + range);
  if (solution) {
    const QRect swatch(bar.left(), ticks.bottom() + 4, 14, fm.height() - 4);
    p.fillRect(swatch, detail::oneSidedColor());
    p.drawText(QPoint(swatch.right() + 6, ticks.bottom() + 2 + fm.ascent()), oneSided);
  }
}

}  // namespace gts::ui
