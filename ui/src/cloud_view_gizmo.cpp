// CloudView's pose gizmo: showing it on the selected instance, and the mouse and key events
// that drag its handles instead of reaching VTK's trackball camera.
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>

#include <QKeyEvent>
#include <QMouseEvent>

#include "gts/ui/cloud_view.h"
#include "gts/ui/cloud_view_scene.h"
#include "gts/ui/pose_gizmo.h"

namespace gts::ui {

void CloudView::showPoseGizmo(const Eigen::Isometry3d& pose, double size) {
  // The user's hand owns the pose until the release; a pose from the caller now would be
  // older than what is on screen.
  if (gizmoGrabbed_) return;
  gizmoInstance_ = scene_->selectedInstance();
  gizmo_->setPixelRatio(devicePixelRatioF());
  gizmo_->show(pose, size, scene_->instanceLocalCentre(gizmoInstance_));
  requestRender();
}

void CloudView::hidePoseGizmo() {
  if (gizmoGrabbed_) cancelPoseDrag();  // the rest of that press stays swallowed
  if (!gizmo_->visible()) return;
  gizmo_->hide();
  gizmoInstance_ = -1;
  unsetCursor();
  requestRender();
}

bool CloudView::isPoseGizmoVisible() const {
  return gizmo_->visible();
}

Eigen::Isometry3d CloudView::poseGizmoPose() const {
  return gizmo_->pose();
}

bool CloudView::isDraggingPose() const {
  return gizmoDragging_;
}

QPointF CloudView::gizmoHandlePosition(GizmoHandle h) const {
  const auto p = gizmo_->grabPoint(h);
  if (!p) return QPointF(-1, -1);
  // Inverse of toDisplay(): device pixels from the bottom edge to logical pixel centres.
  const double dpr = devicePixelRatioF();
  const int deviceHeight = renderWindow()->GetSize()[1];
  return QPointF(p->x() / dpr - 0.5, (deviceHeight - p->y()) / dpr - 0.5);
}

void CloudView::cancelPoseDrag(bool restoreMesh) {
  const bool started = gizmoDragging_;
  const Eigen::Isometry3d start = gizmo_->dragStart();
  gizmo_->cancelDrag();
  gizmo_->setHighlighted(std::nullopt);
  gizmoGrabbed_ = gizmoDragging_ = false;
  gizmoSwallow_ = true;  // the button is still down: its motion must not orbit either
  // The mesh goes back to where the drag began (the bundle's pose, or a pose dragged before
  // whose bundle has not arrived yet).
  if (restoreMesh && started && gizmoInstance_ >= 0) scene_->setDisplayPose(gizmoInstance_, start);
  requestRender();
  if (started) Q_EMIT poseDragged(start);
}

void CloudView::updateGizmoHover(const QPoint& pos) {
  double x = 0, y = 0;
  toDisplay(pos, &x, &y);
  const auto h = gizmo_->handleAt(x, y);
  if (gizmo_->setHighlighted(h)) requestRender();
  if (h)
    setCursor(Qt::OpenHandCursor);
  else
    unsetCursor();
}

bool CloudView::gizmoMouseEvent(QMouseEvent* event) {
  double x = 0, y = 0;
  toDisplay(event->pos(), &x, &y);
  switch (event->type()) {
    case QEvent::MouseButtonPress:
    case QEvent::MouseButtonDblClick: {
      // Other buttons while a handle is held would orbit or zoom mid-drag.
      if (gizmoGrabbed_ || gizmoSwallow_) return true;
      if (event->button() != Qt::LeftButton || !gizmo_->visible()) return false;
      const auto h = gizmo_->handleAt(x, y);
      if (!h) return false;
      gizmo_->setPixelRatio(devicePixelRatioF());
      gizmo_->beginDrag(*h, x, y);
      gizmoGrabbed_ = true;
      gizmoDragging_ = false;
      gizmoPressPos_ = event->pos();
      clickCandidate_ = false;
      setFocus(Qt::MouseFocusReason);  // so that Escape reaches this widget
      setCursor(Qt::ClosedHandCursor);
      requestRender();
      return true;
    }
    case QEvent::MouseMove: {
      if (gizmoSwallow_) return true;
      if (!gizmoGrabbed_) {
        if (gizmo_->visible() && event->buttons() == Qt::NoButton) updateGizmoHover(event->pos());
        return false;
      }
      if (event->pos() == gizmoPressPos_) return true;
      if (!gizmoDragging_) {
        gizmoDragging_ = true;
        Q_EMIT poseDragStarted(gizmo_->dragStart());
      }
      // Ctrl: step snapping, whole millimetres and degrees (as in most 3D editors).
      const Eigen::Isometry3d pose =
          gizmo_->dragTo(x, y, event->modifiers().testFlag(Qt::ControlModifier));
      if (gizmoInstance_ >= 0) scene_->setDisplayPose(gizmoInstance_, pose);
      requestRender();
      Q_EMIT poseDragged(pose);
      return true;
    }
    case QEvent::MouseButtonRelease: {
      if (!gizmoGrabbed_ && !gizmoSwallow_) return false;
      if (event->button() != Qt::LeftButton) return true;
      const bool finished = gizmoGrabbed_ && gizmoDragging_;
      const Eigen::Isometry3d start = gizmo_->dragStart(), end = gizmo_->pose();
      gizmo_->endDrag();
      gizmoGrabbed_ = gizmoDragging_ = gizmoSwallow_ = false;
      updateGizmoHover(event->pos());
      requestRender();
      if (finished) Q_EMIT poseDragFinished(start, end);
      return true;
    }
    default:
      return false;
  }
}

bool CloudView::gizmoKeyEvent(QKeyEvent* event) {
  if (!gizmoGrabbed_ || event->key() != Qt::Key_Escape) return false;
  // ShortcutOverride first: accepting it keeps a window-wide Escape shortcut from taking the
  // key, which then arrives here as a KeyPress.
  if (event->type() == QEvent::KeyPress) cancelPoseDrag();
  event->accept();
  return true;
}

bool CloudView::event(QEvent* event) {
  switch (event->type()) {
    case QEvent::MouseButtonPress:
    case QEvent::MouseButtonDblClick:
    case QEvent::MouseMove:
    case QEvent::MouseButtonRelease:
      if (gizmoMouseEvent(static_cast<QMouseEvent*>(event))) {
        event->accept();
        return true;
      }
      break;
    case QEvent::Wheel:
      if (gizmoGrabbed_ || gizmoSwallow_) {  // no zoom while a handle is held
        event->accept();
        return true;
      }
      break;
    case QEvent::Leave:
      // The highlight follows the cursor; off the widget nothing is under it.
      if (!gizmoGrabbed_ && gizmo_->setHighlighted(std::nullopt)) requestRender();
      break;
    case QEvent::ShortcutOverride:
    case QEvent::KeyPress:
      if (gizmoKeyEvent(static_cast<QKeyEvent*>(event))) return true;
      break;
    default:
      break;
  }
  return QVTKOpenGLNativeWidget::event(event);
}

}  // namespace gts::ui
