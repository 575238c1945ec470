#pragma once
// The 2D image view of the Inspector: a view's colour image with per-instance overlays
// (silhouette contours, visible / occluded / no-depth parts, boxes, labels), the detector's
// hypotheses as silhouette outlines coloured by match status, and a depth-residual overlay
// (rendered model depth minus observed depth). Zoom about the cursor, pan by dragging, hover
// read-out, click to select an instance or a hypothesis.
//
// Everything that depends on the bundle (the overlay images, contour paths, label texts) is built
// once in setBundle(), a layer toggle or a residual-range change; paintEvent() only scales one
// image and strokes ready-made paths, so it stays cheap while panning and hovering.
#include <QImage>
#include <QLineF>
#include <QPainterPath>
#include <QPoint>
#include <QPointF>
#include <QPolygonF>
#include <QRectF>
#include <QString>
#include <QWidget>
#include <array>
#include <map>
#include <memory>
#include <utility>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "gts/ui/view_bundle.h"

namespace gts::ui {

namespace detail {
struct ImageOverlays;
}

enum class ImageLayer {
  Contours,      // ground-truth silhouette outlines (dashed when FullyOccluded); markers of
                 // instances without a mesh
  VisibleParts,  // fill: visible tint, occluded stripes, no-depth dots (with a key)
  Boxes,         // 2D boxes of the silhouettes
  Labels,        // per-instance tags: index, object, label, visible fraction
  Residual,      // rendered minus observed depth, blue - white - red (with a key)
  Hypotheses,    // hypothesis outlines by match status, missed ground truth, the selected
                 // hypothesis' tag
  Clusters,      // the detector's segmentation: each cluster's mask, tinted, numbered
  // the global verification's solution (its kept hypotheses and the table) rendered minus
  // observed depth, as Residual; grey where only one of them has depth (with a key)
  SolutionResidual,
};
inline constexpr int kImageLayerCount = 8;

class ImageView : public QWidget {
  Q_OBJECT
 public:
  explicit ImageView(QWidget* parent = nullptr);
  ~ImageView() override;

  // One CV_8U mask (255 = the hypothesis' mesh renders there, rendered alone) per
  // bundle.hypotheses entry, at view->intrinsics; an empty Mat for a hypothesis without a mesh.
  // Uses no Qt object, so a loader may call it on a worker thread and pass the result to
  // setBundle().
  static std::vector<cv::Mat> computeHypothesisMasks(const ViewBundle& bundle);

  // Shows `bundle` (nullptr clears the view). The hypothesis masks are taken from
  // `hypothesisMasks` (as from computeHypothesisMasks()), else from bundle->hypothesisMasks,
  // whichever has one per hypothesis; failing both they are computed here, on the calling
  // thread. The zoom and pan are kept when the new image has the size of the old one (so one can
  // flip through views looking at the same spot), otherwise the image is fitted. The selections
  // are reset to none.
  void setBundle(std::shared_ptr<const ViewBundle> bundle,
                 std::vector<cv::Mat> hypothesisMasks = {});
  std::shared_ptr<const ViewBundle> bundle() const { return bundle_; }
  // Shown in the middle of the view instead of "No view" while there is no image (why a view
  // is empty); setBundle() with a view clears it.
  void setPlaceholderText(const QString& text);
  QString placeholderText() const { return placeholder_; }
  // The masks in use, one per hypothesis (for the docks and for tests).
  const std::vector<cv::Mat>& hypothesisMasks() const;

  // Human names of objects for the labels ("cereal_box"); ids without a name show as "obj N".
  void setObjectNames(std::map<int, QString> names);

  // Defaults: every layer visible except Residual.
  void setLayerVisible(ImageLayer layer, bool visible);
  bool layerVisible(ImageLayer layer) const;

  // The residual colour map saturates at +-range metres (default 0.03).
  void setResidualRange(double metres);
  double residualRange() const { return residualRange_; }

  // -1 = none. Out-of-range indices are treated as none.
  void setSelectedInstance(int index);
  int selectedInstance() const { return selectedInstance_; }
  void setSelectedHypothesis(int index);
  int selectedHypothesis() const { return selectedHypothesis_; }

  // Widget pixels per image pixel.
  double zoom() const { return zoom_; }
  // Zooms keeping the image point under `anchor` (widget coordinates) where it is.
  void setZoom(double zoom, QPointF anchor);
  void setZoom(double zoom) { setZoom(zoom, QPointF(width() / 2.0, height() / 2.0)); }
  // Fits the whole image into the widget, centred; stays fitted on resize until zoomed or panned.
  void fitToWindow();
  bool isFitted() const { return fitted_; }

  // Image coordinates: pixel (u, v) covers [u, u+1) x [v, v+1).
  QPointF imageToWidget(QPointF imagePoint) const;
  QPointF widgetToImage(QPointF widgetPoint) const;
  // The pixel centre of (u, v) in widget coordinates.
  QPointF pixelCentre(int u, int v) const { return imageToWidget(QPointF(u + 0.5, v + 0.5)); }
  // The image pixel under a widget point, or (-1, -1) outside the image.
  QPoint pixelAt(QPointF widgetPoint) const;
  QSize imageSize() const;

  // The front-most ground-truth instance rendered at pixel (u, v), or -1.
  int instanceAt(int u, int v) const;
  // Every instance whose silhouette covers (u, v), the front-most first.
  std::vector<int> instancesAt(int u, int v) const;
  // Hypotheses whose silhouette covers (u, v), the smallest silhouette first.
  std::vector<int> hypothesesAt(int u, int v) const;

  // Numbered point markers drawn over everything (the picks of a point-pair placement): image
  // coordinates, and whether each is a model point (a ring) or a scene point (a cross).
  struct Marker {
    QPointF image;
    bool onModel = false;
    QString text;
    bool linked = false;  // joined by a line to the marker before it (a measured distance)
  };
  void setMarkers(std::vector<Marker> markers);
  // The detector's candidate selected in the Hypotheses dock (null: none; a new bundle clears
  // it): the outline of its projected model and a line from each RANSAC inlier's feature pixel
  // to where its matched model point projects (image_view_candidate.cpp).
  void setCandidate(std::shared_ptr<const CandidateOverlay> candidate);
  int candidateLineCount() const { return int(candidateLines_.size()); }
  // The detector's clusters drawn by the Clusters layer (one path per cluster).
  int clusterCount() const { return int(clusterPaths_.size()); }
  // Pixels the SolutionResidual layer colours (both depths, or one of them, known).
  int solutionResidualPixels() const;
  const std::vector<Marker>& markers() const { return markers_; }

  // The instances' tags as last painted (widget coordinates): the tag, where its leader line
  // ends on the object and whether one is drawn, and whether no place clear of the object's own
  // visible pixels was found.
  struct LabelTag {
    int instance = -1;
    QRectF tag;
    QPointF anchor;
    bool leader = false;
    bool overOwnPixels = false;
  };
  const std::vector<LabelTag>& labelTags() const { return labelTags_; }

  // The view as painted, at `size` (the zoom and pan are fitted to it for the call only).
  QImage renderToImage(QSize size);

  QSize sizeHint() const override { return QSize(800, 600); }
  QSize minimumSizeHint() const override { return QSize(160, 120); }

 Q_SIGNALS:
  // A click (press and release without dragging) on pixels of an instance; repeated clicks on
  // the same spot cycle through the instances stacked there (so occluded ones can be reached).
  void instanceClicked(int index);
  // Likewise on a hypothesis silhouette, while the Hypotheses layer is shown. A click can emit
  // both signals.
  void hypothesisClicked(int index);
  // A click on neither.
  void backgroundClicked();
  // Every click (press and release without dragging) on the image, before the signals above.
  void pixelClicked(int u, int v);
  // The cursor moved onto another image pixel. depthMetres: observed depth (0 = none);
  // instanceIndex: front-most rendered instance (-1 = none).
  void hovered(int u, int v, double depthMetres, int instanceIndex);
  // The cursor left the image (or the widget).
  void left();
  void zoomChanged(double zoom);

 protected:
  void paintEvent(QPaintEvent* event) override;
  void resizeEvent(QResizeEvent* event) override;
  void wheelEvent(QWheelEvent* event) override;
  void mousePressEvent(QMouseEvent* event) override;
  void mouseMoveEvent(QMouseEvent* event) override;
  void mouseReleaseEvent(QMouseEvent* event) override;
  void mouseDoubleClickEvent(QMouseEvent* event) override;
  void leaveEvent(QEvent* event) override;
  void keyPressEvent(QKeyEvent* event) override;

 private:
  void paintMarkers(QPainter& p) const;
  void paintClusters(QPainter& p) const;   // image coordinates
  void paintCandidate(QPainter& p) const;  // image coordinates
  void rebuildClusters();
  void rebuildComposite();
  void rebuildResidual();
  void updateHover(QPointF widgetPoint);
  void clearHover();
  void click(QPointF widgetPoint);
  void clampOffset();
  QString hoverText() const;
  // Painting (image_view_paint.cpp). paintView() draws everything but the hover read-out into
  // `target` with the current transform; the outlines are stroked with the painter in image
  // coordinates, the tags and keys in widget coordinates.
  void paintView(QPainter& p, const QRect& target);
  void paintInstances(QPainter& p) const;   // image coordinates
  void paintHypotheses(QPainter& p) const;  // image coordinates
  void paintLabels(QPainter& p) const;
  // Keys to the fill styles and the residual colours (image_view_legend.cpp).
  void paintLegends(QPainter& p) const;
  void paintHoverBox(QPainter& p) const;

  std::shared_ptr<const ViewBundle> bundle_;
  std::unique_ptr<detail::ImageOverlays> overlays_;
  std::map<int, QString> objectNames_;
  std::array<bool, kImageLayerCount> layers_{};
  double residualRange_ = 0.03;
  std::vector<Marker> markers_;
  std::vector<QPainterPath> clusterPaths_;
  std::shared_ptr<const CandidateOverlay> candidate_;
  QPolygonF candidateOutline_;          // image coordinates
  std::vector<QLineF> candidateLines_;  // feature pixel -> projected model point
  QString placeholder_;
  int selectedInstance_ = -1, selectedHypothesis_ = -1;
  // Label placement (image_view_paint.cpp): each tag's centre relative to its anchor, kept for
  // the view in tagsView_ (scene, view) so tags stay put from one paint and one edit to the next.
  struct TagOffset {
    int objectId = 0;
    QPointF offset;
  };
  mutable std::map<int, TagOffset> tagOffsets_;
  mutable std::vector<LabelTag> labelTags_;
  std::pair<int, int> tagsView_{-1, -1};

  // View transform: widget = offset_ + zoom_ * image.
  double zoom_ = 1.0;
  QPointF offset_;
  bool fitted_ = true;

  // Mouse state.
  bool pressed_ = false, dragging_ = false;
  QPointF pressPos_, lastDragPos_;
  QPoint hoverPixel_{-1, -1};
  QPointF hoverWidget_;
  QPoint lastClickPixel_{-1, -1};
  int lastClickedInstance_ = -1, lastClickedHypothesis_ = -1;
};

}  // namespace gts::ui
