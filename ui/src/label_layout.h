#pragma once
// Where the 2D view puts the tags that name its objects: beside each object, joined to it by a
// leader line, never over the object's own visible pixels, as little as possible over other
// objects or other tags, and where it was last time unless a much better place has opened up
// (so tags do not jump after an edit or while panning).
//
// Written here rather than taken from a library: the label-placement libraries of the field
// (cartographic ones) place labels on maps with their own feature model and no Qt/OpenCV
// geometry; this is a small scored search over candidate positions, on coarse integral images
// of the objects' pixels so a paint stays cheap.
#include <QPointF>
#include <QRect>
#include <QRectF>
#include <QSize>
#include <QSizeF>
#include <QTransform>
#include <optional>
#include <vector>

#include <opencv2/core/mat.hpp>

namespace gts::ui::detail {

// The objects' pixels on a grid of kCell x kCell image pixels: per object an integral image of
// its own pixels, and one of every object's. Queries round outwards to whole cells, so "no own
// pixel under a rectangle" is never claimed wrongly.
class PixelCover {
 public:
  static constexpr int kCell = 4;
  PixelCover() = default;
  // One CV_8U mask (non-zero = the object's pixel) per object, each of `imageSize` or empty.
  PixelCover(const std::vector<cv::Mat>& masks, QSize imageSize);
  // Pixels of object `i` / of every object inside `imageRect` (image coordinates).
  double own(int i, const QRectF& imageRect) const;
  double all(const QRectF& imageRect) const;
  int objectCount() const { return static_cast<int>(integrals_.size()); }

 private:
  double sum(const cv::Mat& integral, const QRectF& imageRect) const;
  std::vector<cv::Mat> integrals_;  // CV_64F, (rows+1) x (cols+1) cells; empty: no pixels
  cv::Mat allIntegral_;
  int cols_ = 0, rows_ = 0;
};

// One tag to place, in widget coordinates.
struct LabelRequest {
  QPointF anchor;          // where the leader ends: a point well inside the object's visible pixels
  QSizeF size;             // of the tag
  double reach = 0;        // how far from the anchor the object's pixels go (its box's diagonal)
  double minDistance = 0;  // keep the tag this far from the anchor (e.g. clear of a marker)
  int object = -1;         // the object's index in the PixelCover; -1: it has no pixels there
  // Where the tag's centre was last time, relative to the anchor.
  std::optional<QPointF> previousOffset;
};

struct LabelPlacement {
  QRectF tag;
  bool leader = false;  // draw a line from the tag to the anchor (the tag is not touching it)
  QPointF leaderFrom;   // the point of the tag nearest the anchor
  bool overOwnPixels = false;  // no place free of the object's own pixels was found
};

// Places the tags in the order given (the first gets the best place), each kept inside `bounds`
// and clear of `placed` (rectangles already drawn, e.g. other marks) and of the tags before it
// where there is room. `widgetToImage` maps widget to image coordinates.
std::vector<LabelPlacement> layoutLabels(const std::vector<LabelRequest>& requests,
                                         const PixelCover& cover, const QTransform& widgetToImage,
                                         const QRect& bounds, std::vector<QRectF> placed = {});

// `r` moved (not shrunk) to lie inside `bounds` as far as it fits.
QRectF keptInside(QRectF r, const QRect& bounds);

// The point of a CV_8U mask farthest from its border (the centre of its largest inscribed
// circle), in image coordinates at the pixel's centre; nullopt for an empty mask.
std::optional<QPointF> innermostPoint(const cv::Mat& mask);

}  // namespace gts::ui::detail
