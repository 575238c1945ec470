#include "label_layout.h"

#include <QLineF>
#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

namespace gts::ui::detail {

namespace {

// Costs, in widget pixels of leader length: a tag over another object's pixels costs as much as
// a leader this much longer (per whole tag covered), one over another tag far more, one over
// its own object's visible pixels more still. Moving a tag from where it was costs this much per
// pixel moved, so it stays unless a place that much better opens up.
constexpr double kOtherObjectCost = 300, kTagOverlapCost = 20000, kOwnPixelCost = 1e6;
constexpr double kMoveCost = 0.8;
// A leader line through another tag (or a tag over another's leader) reads as pointing there.
constexpr double kLeaderCrossCost = 200;
constexpr int kDirections = 16;
// Offsets tried beyond the first distance along a ray where the tag is clear of its object.
constexpr double kExtraGaps[] = {0, 8, 24};

QPointF nearestPointOf(const QRectF& r, QPointF p) {
  return QPointF(std::clamp(p.x(), r.left(), r.right()), std::clamp(p.y(), r.top(), r.bottom()));
}

double length(QPointF v) {
  return std::hypot(v.x(), v.y());
}

// The tag of `size` whose boundary meets the ray from `anchor` along unit `dir` at distance `d`,
// lying beyond that point: its left edge for a ray to the right, its top-left corner for one
// down and to the right, and so on in between.
QRectF tagOnRay(QPointF anchor, QPointF dir, double d, QSizeF size) {
  const double m = std::max(std::abs(dir.x()), std::abs(dir.y()));
  const QPointF centre =
      anchor + dir * d + QPointF(dir.x() * size.width() / 2, dir.y() * size.height() / 2) / m;
  return QRectF(centre - QPointF(size.width() / 2, size.height() / 2), size);
}

// Whether segment `l` passes through rectangle `r`.
bool crosses(const QLineF& l, const QRectF& r) {
  if (r.contains(l.p1()) || r.contains(l.p2())) return true;
  const QPointF c[4] = {r.topLeft(), r.topRight(), r.bottomRight(), r.bottomLeft()};
  for (int k = 0; k < 4; ++k)
    if (l.intersects(QLineF(c[k], c[(k + 1) % 4]), nullptr) == QLineF::BoundedIntersection)
      return true;
  return false;
}

struct Scorer {
  const PixelCover& cover;
  const QTransform& toImage;
  const QRect& bounds;
  const std::vector<QRectF>& placed;
  const std::vector<QLineF>& leaders;  // of the tags placed so far

  double ownPixels(const LabelRequest& q, const QRectF& r) const {
    return q.object < 0 ? 0.0 : cover.own(q.object, toImage.mapRect(r));
  }

  double cost(const LabelRequest& q, const QRectF& r) const {
    const QRectF image = toImage.mapRect(r);
    const double area = std::max(1.0, image.width() * image.height());
    const double own = q.object < 0 ? 0.0 : cover.own(q.object, image);
    const double others = std::max(0.0, cover.all(image) - own);
    double overlap = 0;
    for (const QRectF& p : placed) {
      const QRectF i = p.intersected(r);
      if (!i.isEmpty()) overlap += i.width() * i.height();
    }
    const double tagArea = std::max(1.0, r.width() * r.height());
    const QLineF leader(nearestPointOf(r, q.anchor), q.anchor);
    double crossings = 0;
    for (const QRectF& p : placed)
      crossings += leader.length() > 3 && crosses(leader, p);
    for (const QLineF& l : leaders)
      crossings += crosses(l, r);
    return leader.length() + kOtherObjectCost * others / area + kLeaderCrossCost * crossings +
           (overlap > 0 ? kTagOverlapCost * (1 + overlap / tagArea) : 0) +
           (own > 0 ? kOwnPixelCost * (1 + own / area) : 0);
  }
};

std::vector<QRectF> candidatesFor(const LabelRequest& q, const Scorer& s) {
  std::vector<QRectF> out;
  const double step = 6;
  const double maxDistance = q.reach + std::max(q.size.width(), q.size.height()) + 40;
  for (int k = 0; k < kDirections; ++k) {
    const double a = 2 * M_PI * k / kDirections;
    const QPointF dir(std::cos(a), -std::sin(a));
    // March out until the tag is clear of its own object's pixels.
    double d = q.minDistance;
    while (d < maxDistance && s.ownPixels(q, tagOnRay(q.anchor, dir, d, q.size)) > 0)
      d += step;
    for (double gap : kExtraGaps)
      out.push_back(keptInside(tagOnRay(q.anchor, dir, d + gap, q.size), s.bounds));
    // And on out until it is clear of every object, where the objects stand close together.
    while (d < maxDistance &&
           s.cover.all(s.toImage.mapRect(tagOnRay(q.anchor, dir, d, q.size))) > 0)
      d += step;
    out.push_back(keptInside(tagOnRay(q.anchor, dir, d, q.size), s.bounds));
  }
  return out;
}

}  // namespace

QRectF keptInside(QRectF r, const QRect& bounds) {
  r.moveLeft(std::clamp(r.left(), double(bounds.left()),
                        std::max(double(bounds.left()), bounds.right() + 1 - r.width())));
  r.moveTop(std::clamp(r.top(), double(bounds.top()),
                       std::max(double(bounds.top()), bounds.bottom() + 1 - r.height())));
  return r;
}

PixelCover::PixelCover(const std::vector<cv::Mat>& masks, QSize imageSize) {
  cols_ = (imageSize.width() + kCell - 1) / kCell;
  rows_ = (imageSize.height() + kCell - 1) / kCell;
  cv::Mat all(rows_, cols_, CV_32F, cv::Scalar(0));
  for (const cv::Mat& m : masks) {
    cv::Mat cells(rows_, cols_, CV_32F, cv::Scalar(0));
    bool any = false;
    if (!m.empty() && m.type() == CV_8U && m.cols == imageSize.width() &&
        m.rows == imageSize.height()) {
      // Pixel counts per cell, over the mask's bounding box only.
      const cv::Rect box = cv::boundingRect(m);
      for (int v = box.y; v < box.y + box.height; ++v) {
        const unsigned char* row = m.ptr<unsigned char>(v);
        float* out = cells.ptr<float>(v / kCell);
        for (int u = box.x; u < box.x + box.width; ++u)
          if (row[u]) out[u / kCell] += 1.0f;
      }
      any = box.area() > 0;
    }
    cv::Mat integral;
    if (any) {
      all += cells;
      cv::integral(cells, integral, CV_64F);
    }
    integrals_.push_back(integral);
  }
  cv::integral(all, allIntegral_, CV_64F);
}

double PixelCover::sum(const cv::Mat& integral, const QRectF& r) const {
  if (integral.empty()) return 0;
  const int x0 = std::clamp(int(std::floor(r.left() / kCell)), 0, cols_);
  const int y0 = std::clamp(int(std::floor(r.top() / kCell)), 0, rows_);
  const int x1 = std::clamp(int(std::ceil(r.right() / kCell)), 0, cols_);
  const int y1 = std::clamp(int(std::ceil(r.bottom() / kCell)), 0, rows_);
  if (x1 <= x0 || y1 <= y0) return 0;
  return integral.at<double>(y1, x1) - integral.at<double>(y0, x1) - integral.at<double>(y1, x0) +
         integral.at<double>(y0, x0);
}

double PixelCover::own(int i, const QRectF& r) const {
  return i >= 0 && i < objectCount() ? sum(integrals_[i], r) : 0.0;
}

double PixelCover::all(const QRectF& r) const {
  return sum(allIntegral_, r);
}

std::vector<LabelPlacement> layoutLabels(const std::vector<LabelRequest>& requests,
                                         const PixelCover& cover, const QTransform& widgetToImage,
                                         const QRect& bounds, std::vector<QRectF> placed) {
  std::vector<LabelPlacement> out;
  out.reserve(requests.size());
  std::vector<QLineF> leaders;
  for (const LabelRequest& q : requests) {
    const Scorer s{cover, widgetToImage, bounds, placed, leaders};
    std::vector<QRectF> candidates = candidatesFor(q, s);
    std::optional<QPointF> previousCentre;
    if (q.previousOffset) {
      previousCentre = q.anchor + *q.previousOffset;
      candidates.push_back(keptInside(
          QRectF(*previousCentre - QPointF(q.size.width() / 2, q.size.height() / 2), q.size),
          bounds));
    }
    QRectF best;
    double bestCost = 0;
    for (const QRectF& c : candidates) {
      double cost = s.cost(q, c);
      if (previousCentre) cost += kMoveCost * length(c.center() - *previousCentre);
      if (best.isNull() || cost < bestCost) {
        best = c;
        bestCost = cost;
      }
    }
    LabelPlacement p;
    p.tag = best;
    p.overOwnPixels = s.ownPixels(q, best) > 0;
    p.leaderFrom = nearestPointOf(best, q.anchor);
    p.leader = bounds.contains(q.anchor.toPoint()) && length(p.leaderFrom - q.anchor) > 3;
    placed.push_back(best);
    if (p.leader) leaders.emplace_back(p.leaderFrom, q.anchor);
    out.push_back(p);
  }
  return out;
}

std::optional<QPointF> innermostPoint(const cv::Mat& mask) {
  if (mask.empty() || mask.type() != CV_8U) return std::nullopt;
  const cv::Rect box = cv::boundingRect(mask);
  if (box.area() == 0) return std::nullopt;
  // A one-pixel frame of background, so the box's own edges count as the mask's border.
  cv::Mat roi(box.height + 2, box.width + 2, CV_8U, cv::Scalar(0));
  mask(box).copyTo(roi(cv::Rect(1, 1, box.width, box.height)));
  cv::Mat distance;
  cv::distanceTransform(roi, distance, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  cv::Point at;
  cv::minMaxLoc(distance, nullptr, nullptr, nullptr, &at);
  return QPointF(box.x + at.x - 1 + 0.5, box.y + at.y - 1 + 0.5);
}

}  // namespace gts::ui::detail
