// The detector's explanation in the 2D view: its clusters (the Clusters layer) and the
// candidate selected in the Hypotheses dock with its inliers.
#include <QPainter>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "gts/detect/detector.h"
#include "gts/ui/image_view.h"
#include "gts/ui/object_palette.h"
#include "image_view_overlays.h"

namespace gts::ui {

namespace {
const QColor kCandidate(255, 50, 215);  // as in the 3D view
const QColor kInlier(255, 240, 75);
}  // namespace

void ImageView::rebuildClusters() {
  clusterPaths_.clear();
  if (!bundle_ || !bundle_->detections) return;
  for (const detect::Cluster& c : bundle_->detections->segmentation.clusters)
    clusterPaths_.push_back(c.mask.empty() ? QPainterPath() : detail::contourPath(c.mask));
}

void ImageView::paintClusters(QPainter& p) const {
  for (std::size_t i = 0; i < clusterPaths_.size(); ++i) {
    // A hue per cluster (not per object: a cluster is not yet an object).
    const QColor hue = QColor::fromHsv(int((i * 67) % 360), 200, 255);
    QColor fill = hue;
    fill.setAlpha(70);
    p.fillPath(clusterPaths_[i], fill);
    p.setPen(QPen(hue, 1.0 / zoom_));
    p.drawPath(clusterPaths_[i]);
    const QRectF box = clusterPaths_[i].boundingRect();
    p.drawText(box.topLeft() + QPointF(2, 12), QString("C%1").arg(i + 1));
  }
}

void ImageView::setCandidate(std::shared_ptr<const CandidateOverlay> candidate) {
  candidate_ = std::move(candidate);
  candidateOutline_.clear();
  candidateLines_.clear();
  if (candidate_ && bundle_ && bundle_->view) {
    const CameraIntrinsics& k = bundle_->view->intrinsics;
    // The outline of the projected model: the convex hull of its vertices in front of the
    // camera (cheap enough on the GUI thread, and all a glance needs to see where it sits).
    if (candidate_->mesh) {
      std::vector<cv::Point2f> projected;
      for (const Eigen::Vector3f& v : candidate_->mesh->vertices) {
        const Eigen::Vector3d c = candidate_->pose * v.cast<double>();
        if (c.z() <= 1e-3) continue;
        const Eigen::Vector2d px = k.project(c);
        projected.emplace_back(float(px.x()), float(px.y()));
      }
      if (projected.size() >= 3) {
        std::vector<cv::Point2f> hull;
        cv::convexHull(projected, hull);
        for (const cv::Point2f& h : hull)
          candidateOutline_ << QPointF(h.x, h.y);
      }
    }
    for (std::size_t i = 0; i < candidate_->pixels.size() && i < candidate_->modelPoints.size();
         ++i) {
      const Eigen::Vector3d& m = candidate_->modelPoints[i];
      if (m.z() <= 1e-3) continue;
      const Eigen::Vector2d to = k.project(m);
      candidateLines_.emplace_back(
          QPointF(candidate_->pixels[i].x() + 0.5, candidate_->pixels[i].y() + 0.5),
          QPointF(to.x(), to.y()));
    }
  }
  update();
}

void ImageView::paintCandidate(QPainter& p) const {
  if (!candidate_) return;
  const double px = 1.0 / zoom_;  // one screen pixel in image coordinates
  p.setPen(QPen(kCandidate, 2.5 * px, Qt::DashLine));
  p.drawPolygon(candidateOutline_);
  p.setPen(QPen(kInlier, 1.5 * px));
  for (const QLineF& l : candidateLines_) {
    p.drawLine(l);
    p.setBrush(kInlier);
    p.drawEllipse(l.p1(), 2.5 * px, 2.5 * px);  // the feature
    p.setBrush(Qt::NoBrush);
    p.drawEllipse(l.p2(), 2.5 * px, 2.5 * px);  // the model point, hollow
  }
}

}  // namespace gts::ui
