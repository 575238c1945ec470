#pragma once
// What ImageView builds from a bundle once and then only paints: raster layers as QImages at the
// image's resolution, and the vector layers (contours, boxes) as paths in image coordinates, where
// pixel (u, v) covers [u, u+1) x [v, v+1).
#include <QColor>
#include <QImage>
#include <QPainterPath>
#include <QRectF>
#include <QString>
#include <map>
#include <optional>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "gts/ui/view_bundle.h"
#include "label_layout.h"

namespace gts::ui::detail {

struct InstanceOverlay {
  int objectId = 0;
  QColor color;
  QPainterPath contour;  // empty when there is no silhouette
  QRectF box;            // bounding box of the silhouette; null when none
  bool fullyOccluded = false;
  bool missed = false;
  // Where to put the marker and label of an instance without a silhouette (no mesh or no
  // visibility): its model origin projected, when in front of the camera.
  bool hasAnchor = false;
  QPointF anchor;
  QString title;   // "#2 obj 5 cereal_box"
  QString detail;  // "Partial · 42 % visible"
  QString brief;   // one line for the unselected tag: "#2 cereal_box · partial 42 %"
  // Where a tag's leader line ends: the point deepest inside the instance's visible pixels (its
  // silhouette's when none is visible); else the anchor above, when there is one.
  std::optional<QPointF> labelAnchor;
};

struct HypothesisDrawing {
  QColor color;
  QPainterPath contour;
  QRectF box;
  bool declared = true;
  int area = 0;  // silhouette pixels, to prefer small ones when several cover a click
  QString title;
};

struct ImageOverlays {
  QImage base;       // Format_RGB32: the colour image (or the depth as grey when no colour)
  QImage fill;       // Format_ARGB32_Premultiplied: visible / occluded / no-depth styles
  QImage residual;   // Format_ARGB32_Premultiplied: diverging map of rendered - observed depth
  QImage composite;  // base with the raster layers that are switched on
  int residualPixels = 0;   // pixels with both rendered and observed depth
  QImage solutionResidual;  // the same for the verification's solution (ViewBundle)
  int solutionResidualPixels = 0;
  std::vector<InstanceOverlay> instances;
  std::vector<HypothesisDrawing> hypotheses;
  std::vector<cv::Mat> hypothesisMasks;
  PixelCover labelCover;  // the instances' visible pixels, which their tags keep clear of
};

// True when `m` is a non-empty CV_8U image of `size` (masks of another size are ignored rather
// than indexed out of bounds).
bool maskFits(const cv::Mat& m, QSize size);

// The fill layer's textures, shared with its legend: no-depth pixels are dotted, occluded ones
// striped "/" behind a labelled object and "\" behind clutter; the other pixels of those
// parts get a faint tint.
inline bool noDepthDot(int u, int v) {
  return u % 4 < 2 && v % 4 < 2;
}
inline bool occludedStripe(bool byLabelled, int u, int v) {
  return (byLabelled ? (u + v) % 7 : ((u - v) % 7 + 7) % 7) < 2;
}
// Opacities of the fill styles (0-255).
inline constexpr int kTintAlpha = 105, kFaintAlpha = 35, kStripeAlpha = 215, kDotAlpha = 170;

QImage makeBaseImage(const View& view);
QImage makeFillImage(const ViewBundle& bundle, QSize size);
// `pixels` (optional) receives the number of pixels that have a residual.
QImage makeResidualImage(const ViewBundle& bundle, QSize size, double range, int* pixels = nullptr);
// The map of `rendered` minus `observed` (CV_32F, metres, 0 or NaN without depth) over `range`;
// with `oneSided`, pixels only one of them has depth for are grey (what the verification's
// reward counts against a solution).
QImage makeDepthResidualImage(const cv::Mat& rendered, const cv::Mat& observed, QSize size,
                              double range, bool oneSided, int* pixels = nullptr);
// Both residual layers of `bundle` (the labels' and the verification's) into `o`, with their pixel
// counts; `bundle.view` must be set.
void makeResidualImages(const ViewBundle& bundle, QSize size, double range, ImageOverlays& o);
// The colour of the one-sided pixels, shared with the legend.
QColor oneSidedColor();
std::vector<InstanceOverlay> makeInstanceOverlays(const ViewBundle& bundle, QSize size,
                                                  const std::map<int, QString>& names);
// One mask per instance of the pixels its tag must not cover: the visible ones (BOP mask_visib).
PixelCover makeLabelCover(const ViewBundle& bundle, QSize size);
std::vector<HypothesisDrawing> makeHypothesisDrawings(const ViewBundle& bundle, QSize size,
                                                      const std::vector<cv::Mat>& masks,
                                                      const std::map<int, QString>& names);
// Outlines of the 255 regions of a CV_8U mask (holes included) through the boundary pixels'
// centres.
QPainterPath contourPath(const cv::Mat& mask);
// Diverging map for t in [-1, 1]: blue, white at 0, red.
QColor residualColor(double t);
QColor hypothesisColor(HypothesisStatus status);
QString objectName(int objectId, const std::map<int, QString>& names);
// "7 mm", "2.5 cm", "12 cm".
QString lengthText(double metres);

}  // namespace gts::ui::detail
