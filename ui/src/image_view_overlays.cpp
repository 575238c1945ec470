// Building ImageView's overlays from a bundle: done once per bundle (or per residual-range
// change), never per paint.
#include "image_view_overlays.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>

#include <opencv2/imgproc.hpp>

#include "gts/common/error.h"
#include "gts/render/renderer.h"
#include "gts/ui/image_view.h"
#include "gts/ui/object_palette.h"
#include "label_text.h"
#include "number_text.h"

namespace gts::ui {

namespace detail {

namespace {

QRgb premultiplied(const QColor& c, int alpha) {
  return qPremultiply(qRgba(c.red(), c.green(), c.blue(), alpha));
}

// Source-over of a premultiplied pixel onto another, as QPainter would, without a QPainter per
// pixel.
QRgb over(QRgb src, QRgb dst) {
  const int sa = qAlpha(src), ia = 255 - sa;
  auto mix = [&](int s, int d) { return s + (d * ia + 127) / 255; };
  return qRgba(mix(qRed(src), qRed(dst)), mix(qGreen(src), qGreen(dst)),
               mix(qBlue(src), qBlue(dst)), mix(sa, qAlpha(dst)));
}

const InstanceVisibility* instanceVisibility(const ViewBundle& b, std::size_t i, QSize size) {
  if (!b.visibility || i >= b.visibility->instances.size()) return nullptr;
  const InstanceVisibility& iv = b.visibility->instances[i];
  if (!maskFits(iv.mask, size)) return nullptr;
  return &iv;
}

QString statusText(HypothesisStatus s) {
  switch (s) {
    case HypothesisStatus::TruePositive:
      return QStringLiteral("TP");
    case HypothesisStatus::FalsePositive:
      return QStringLiteral("FP");
    case HypothesisStatus::Ignored:
      return QStringLiteral("ignored");
    case HypothesisStatus::NotDeclared:
      break;
  }
  return QStringLiteral("not declared");
}

QString percent(double fraction) {
  return QString::number(std::lround(100.0 * fraction));
}

}  // namespace

bool maskFits(const cv::Mat& m, QSize size) {
  return !m.empty() && m.type() == CV_8U && m.cols == size.width() && m.rows == size.height();
}

QString objectName(int objectId, const std::map<int, QString>& names) {
  auto it = names.find(objectId);
  QString s = QStringLiteral("obj %1").arg(objectId);
  if (it != names.end() && !it->second.isEmpty()) s += QLatin1Char(' ') + it->second;
  return s;
}

QString lengthText(double metres) {
  const double mm = metres * 1000.0;
  if (std::abs(mm) < 10.0) return QStringLiteral("%1 mm").arg(decimalText(mm, 0));
  return QStringLiteral("%1 cm").arg(decimalText(mm / 10.0, std::abs(mm) < 100 ? 1 : 0));
}

QImage makeBaseImage(const View& view) {
  if (!view.color.empty() && (view.color.type() == CV_8UC3 || view.color.type() == CV_8UC1)) {
    QImage img(view.color.cols, view.color.rows, QImage::Format_RGB32);
    // Format_RGB32 is B, G, R, 0xff in memory on little-endian machines: OpenCV's BGRA.
    cv::Mat wrap(img.height(), img.width(), CV_8UC4, img.bits(), img.bytesPerLine());
    cv::cvtColor(view.color, wrap,
                 view.color.type() == CV_8UC3 ? cv::COLOR_BGR2BGRA : cv::COLOR_GRAY2BGRA);
    return img;
  }
  const int w = view.depth.empty() ? view.intrinsics.width : view.depth.cols;
  const int h = view.depth.empty() ? view.intrinsics.height : view.depth.rows;
  QImage img(std::max(w, 1), std::max(h, 1), QImage::Format_RGB32);
  img.fill(QColor(40, 40, 40));
  if (view.depth.empty() || view.depth.type() != CV_32F) return img;
  // No colour image: the depth as grey, near bright, so the overlays still have a backdrop.
  auto valid = [](float d) { return d > 0 && std::isfinite(d); };
  float lo = 1e30f, hi = 0;
  for (int v = 0; v < h; ++v) {
    const float* d = view.depth.ptr<float>(v);
    for (int u = 0; u < w; ++u)
      if (valid(d[u])) lo = std::min(lo, d[u]), hi = std::max(hi, d[u]);
  }
  const double span = std::max(double(hi) - lo, 1e-6);
  for (int v = 0; v < h; ++v) {
    const float* d = view.depth.ptr<float>(v);
    QRgb* out = reinterpret_cast<QRgb*>(img.scanLine(v));
    for (int u = 0; u < w; ++u) {
      if (!valid(d[u])) continue;
      const int g = 230 - static_cast<int>(180.0 * (d[u] - lo) / span);
      out[u] = qRgb(g, g, g);
    }
  }
  return img;
}

QImage makeFillImage(const ViewBundle& bundle, QSize size) {
  QImage img(size, QImage::Format_ARGB32_Premultiplied);
  img.fill(Qt::transparent);
  if (!bundle.view) return img;
  const auto& instances = bundle.view->instances;
  // Visible and no-depth pixels belong to the front-most instance only, so these first fills
  // never overlap; the occluded parts of instances further back are then hatched over them, so
  // where two objects overlap one sees the front one's tint and the back one's stripes.
  for (int pass = 0; pass < 2; ++pass) {
    for (std::size_t i = 0; i < instances.size(); ++i) {
      const InstanceVisibility* iv = instanceVisibility(bundle, i, size);
      if (!iv || !maskFits(iv->classes, size)) continue;
      const QColor c = objectColor(instances[i].objectId);
      const QRgb tint = premultiplied(c, kTintAlpha), faint = premultiplied(c, kFaintAlpha);
      const QRgb stripe = premultiplied(c, kStripeAlpha), dot = premultiplied(c, kDotAlpha);
      const cv::Rect r = cv::boundingRect(iv->mask);
      for (int v = r.y; v < r.y + r.height; ++v) {
        const unsigned char* cls = iv->classes.ptr<unsigned char>(v);
        QRgb* out = reinterpret_cast<QRgb*>(img.scanLine(v));
        for (int u = r.x; u < r.x + r.width; ++u) {
          const auto k = static_cast<PixelClass>(cls[u]);
          if (pass == 0) {
            if (k == PixelClass::Visible) out[u] = tint;
            // No depth: a dotted texture, so "unknown" does not read as "visible".
            else if (k == PixelClass::NoDepth)
              out[u] = noDepthDot(u, v) ? dot : faint;
          } else {
            // Occluded: diagonal stripes, "/" behind a labelled object, "\" behind clutter.
            const bool byLabelled = k == PixelClass::OccludedByLabelled;
            if (!byLabelled && k != PixelClass::OccludedByUnlabelled) continue;
            if (occludedStripe(byLabelled, u, v))
              out[u] = over(stripe, out[u]);
            else if (qAlpha(out[u]) == 0)
              out[u] = faint;
          }
        }
      }
    }
  }
  return img;
}

QColor residualColor(double t) {
  // Blue - white - red, after ColorBrewer's RdBu stops, so small errors stay pale.
  struct Stop {
    double t;
    int r, g, b;
  };
  static const Stop stops[] = {{-1.0, 33, 102, 172},
                               {-0.5, 103, 169, 207},
                               {0.0, 247, 247, 247},
                               {0.5, 239, 138, 98},
                               {1.0, 178, 24, 43}};
  t = std::clamp(t, -1.0, 1.0);
  for (int k = 0; k < 4; ++k) {
    const Stop& a = stops[k];
    const Stop& b = stops[k + 1];
    if (t > b.t) continue;
    const double f = (t - a.t) / (b.t - a.t);
    auto lerp = [f](int x, int y) { return static_cast<int>(std::lround(x + f * (y - x))); };
    return QColor(lerp(a.r, b.r), lerp(a.g, b.g), lerp(a.b, b.b));
  }
  return QColor(stops[4].r, stops[4].g, stops[4].b);
}

QImage makeResidualImage(const ViewBundle& bundle, QSize size, double range, int* pixels) {
  if (!bundle.view || !bundle.visibility) {
    if (pixels) *pixels = 0;
    QImage img(size, QImage::Format_ARGB32_Premultiplied);
    img.fill(Qt::transparent);
    return img;
  }
  return makeDepthResidualImage(bundle.visibility->renderedDepth, bundle.view->depth, size, range,
                                false, pixels);
}

void makeResidualImages(const ViewBundle& bundle, QSize size, double range, ImageOverlays& o) {
  o.residual = makeResidualImage(bundle, size, range, &o.residualPixels);
  o.solutionResidual = makeDepthResidualImage(bundle.solutionDepth, bundle.view->depth, size, range,
                                              true, &o.solutionResidualPixels);
}

QColor oneSidedColor() {
  return QColor(70, 70, 70);
}

QImage makeDepthResidualImage(const cv::Mat& rendered, const cv::Mat& observed, QSize size,
                              double range, bool oneSided, int* pixels) {
  QImage img(size, QImage::Format_ARGB32_Premultiplied);
  img.fill(Qt::transparent);
  if (pixels) *pixels = 0;
  auto fits = [&](const cv::Mat& m) {
    return !m.empty() && m.type() == CV_32F && m.cols == size.width() && m.rows == size.height();
  };
  if (!fits(rendered) || !fits(observed)) return img;
  // The map is quantised to 256 steps across the range; a table avoids 300k colour lookups.
  QRgb lut[256];
  for (int k = 0; k < 256; ++k)
    lut[k] = premultiplied(residualColor(k / 127.5 - 1.0), 200);
  const QRgb grey = premultiplied(oneSidedColor(), 170);
  const double scale = 127.5 / std::max(range, 1e-6);
  for (int v = 0; v < size.height(); ++v) {
    const float* r = rendered.ptr<float>(v);
    const float* o = observed.ptr<float>(v);
    QRgb* out = reinterpret_cast<QRgb*>(img.scanLine(v));
    for (int u = 0; u < size.width(); ++u) {
      const bool hasR = r[u] > 0, hasO = o[u] > 0 && std::isfinite(o[u]);
      if (hasR && hasO) {
        const double k = std::clamp((r[u] - o[u]) * scale + 127.5, 0.0, 255.0);
        out[u] = lut[static_cast<int>(k)];
      } else if (oneSided && (hasR || hasO)) {
        out[u] = grey;
      } else {
        continue;
      }
      if (pixels) ++*pixels;
    }
  }
  return img;
}

QPainterPath contourPath(const cv::Mat& mask) {
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(mask, contours, cv::RETR_LIST, cv::CHAIN_APPROX_SIMPLE);
  QPainterPath path;
  for (const auto& c : contours) {
    if (c.empty()) continue;
    path.moveTo(c[0].x + 0.5, c[0].y + 0.5);
    for (std::size_t k = 1; k < c.size(); ++k)
      path.lineTo(c[k].x + 0.5, c[k].y + 0.5);
    path.closeSubpath();
  }
  return path;
}

std::vector<InstanceOverlay> makeInstanceOverlays(const ViewBundle& bundle, QSize size,
                                                  const std::map<int, QString>& names) {
  std::vector<InstanceOverlay> out;
  if (!bundle.view) return out;
  const View& view = *bundle.view;
  for (std::size_t i = 0; i < view.instances.size(); ++i) {
    const GtInstance& gt = view.instances[i];
    InstanceOverlay o;
    o.objectId = gt.objectId;
    o.color = objectColor(gt.objectId);
    o.fullyOccluded = gt.label == VisibilityLabel::FullyOccluded;
    o.missed = i < bundle.missed.size() && bundle.missed[i];
    const InstanceVisibility* iv = instanceVisibility(bundle, i, size);
    if (iv) {
      o.contour = contourPath(iv->mask);
      const cv::Rect r = cv::boundingRect(iv->mask);
      if (r.area() > 0) o.box = QRectF(r.x, r.y, r.width, r.height);
    }
    const bool hasMesh = i < bundle.meshes.size() && bundle.meshes[i];
    if (!iv && !hasMesh) {
      // Nothing to outline: mark where the model's origin projects so the instance is findable.
      const Eigen::Vector3d t = gt.pose.translation();
      if (t.z() > 1e-6) {
        const Eigen::Vector2d p = view.intrinsics.project(t);
        o.hasAnchor = true;
        o.anchor = QPointF(p.x() + 0.5, p.y() + 0.5);
      }
    }
    o.title = QStringLiteral("#%1 %2").arg(i).arg(objectName(gt.objectId, names));
    o.detail = labelText(gt.label);
    if (gt.visibleFraction)
      o.detail += QStringLiteral(" · %1 % visible").arg(percent(*gt.visibleFraction));
    else if (iv)
      o.detail +=
          QStringLiteral(" · ≈%1 % visible (rendered)").arg(percent(iv->occluderAwareFraction));
    if (!iv && !hasMesh) o.detail += QStringLiteral(" · no mesh");
    // The brief: the object's name alone (its id when it has none), the label, the fraction.
    const auto named = names.find(gt.objectId);
    o.brief = QStringLiteral("#%1 %2 · %3")
                  .arg(i)
                  .arg(named != names.end() && !named->second.isEmpty()
                           ? named->second
                           : QStringLiteral("obj %1").arg(gt.objectId))
                  .arg(labelText(gt.label));
    if (gt.visibleFraction)
      o.brief += QStringLiteral(" %1 %").arg(percent(*gt.visibleFraction));
    else if (iv)
      o.brief += QStringLiteral(" ≈%1 %").arg(percent(iv->occluderAwareFraction));
    if (iv) {
      o.labelAnchor = maskFits(iv->maskVisib, size) ? innermostPoint(iv->maskVisib) : std::nullopt;
      if (!o.labelAnchor) o.labelAnchor = innermostPoint(iv->mask);
    } else if (o.hasAnchor) {
      o.labelAnchor = o.anchor;
    }
    out.push_back(std::move(o));
  }
  return out;
}

PixelCover makeLabelCover(const ViewBundle& bundle, QSize size) {
  std::vector<cv::Mat> masks;
  if (bundle.view)
    for (std::size_t i = 0; i < bundle.view->instances.size(); ++i) {
      const InstanceVisibility* iv = instanceVisibility(bundle, i, size);
      masks.push_back(iv && maskFits(iv->maskVisib, size) ? iv->maskVisib : cv::Mat());
    }
  return PixelCover(masks, size);
}

QColor hypothesisColor(HypothesisStatus status) {
  switch (status) {
    case HypothesisStatus::TruePositive:
      return truePositiveColor();
    case HypothesisStatus::FalsePositive:
      return falsePositiveColor();
    case HypothesisStatus::Ignored:
      return QColor(175, 175, 175);
    case HypothesisStatus::NotDeclared:
      break;
  }
  return QColor(150, 165, 200);
}

std::vector<HypothesisDrawing> makeHypothesisDrawings(const ViewBundle& bundle, QSize size,
                                                      const std::vector<cv::Mat>& masks,
                                                      const std::map<int, QString>& names) {
  std::vector<HypothesisDrawing> out;
  for (std::size_t k = 0; k < bundle.hypotheses.size(); ++k) {
    const HypothesisOverlay& h = bundle.hypotheses[k];
    HypothesisDrawing d;
    d.color = hypothesisColor(h.status);
    d.declared = h.declared;
    if (k < masks.size() && maskFits(masks[k], size)) {
      d.contour = contourPath(masks[k]);
      const cv::Rect r = cv::boundingRect(masks[k]);
      if (r.area() > 0) d.box = QRectF(r.x, r.y, r.width, r.height);
      d.area = cv::countNonZero(masks[k]);
    }
    d.title = QStringLiteral("H%1 %2 · %3 · %4")
                  .arg(k)
                  .arg(objectName(h.objectId, names))
                  .arg(decimalText(h.score, 2))
                  .arg(statusText(h.status));
    if (h.status == HypothesisStatus::TruePositive && h.matchedInstance >= 0)
      d.title += QStringLiteral(" → #%1").arg(h.matchedInstance);
    if (!h.declared && h.status != HypothesisStatus::NotDeclared)
      d.title += QStringLiteral(" (not declared)");
    out.push_back(std::move(d));
  }
  return out;
}

}  // namespace detail

std::vector<cv::Mat> ImageView::computeHypothesisMasks(const ViewBundle& bundle) {
  std::vector<cv::Mat> masks(bundle.hypotheses.size());
  if (!bundle.view || bundle.hypotheses.empty()) return masks;
  Renderer renderer;
  // Hypotheses of one object share its mesh: build its BVH once.
  std::unordered_map<const Mesh*, int> handles;
  RenderOptions idOnly;
  idOnly.depth = false;
  for (std::size_t k = 0; k < bundle.hypotheses.size(); ++k) {
    const HypothesisOverlay& h = bundle.hypotheses[k];
    if (!h.mesh || h.mesh->empty()) continue;
    auto it = handles.find(h.mesh.get());
    if (it == handles.end()) {
      int handle = -1;
      try {
        handle = renderer.addMesh(h.mesh);
      } catch (const std::exception&) {
        // A broken mesh only loses its outline; the hypothesis stays listed in the docks.
      }
      it = handles.emplace(h.mesh.get(), handle).first;
    }
    if (it->second < 0) continue;
    const RenderOutput r = renderer.render(bundle.view->intrinsics, {{it->second, h.pose}}, idOnly);
    masks[k] = r.instanceId >= 0;
  }
  return masks;
}

}  // namespace gts::ui
