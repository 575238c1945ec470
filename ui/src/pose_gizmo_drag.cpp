// PoseGizmo's drags: from mouse positions on screen to a pose moved along or turned about one
// of the object's axes.
#include <vtkCamera.h>
#include <vtkRenderer.h>

#include <algorithm>
#include <cmath>

#include "gts/ui/pose_gizmo.h"

namespace gts::ui {

std::optional<double> PoseGizmo::axisParameter(const Eigen::Vector3d& origin,
                                               const Eigen::Vector3d& axis,
                                               const Eigen::Vector2d& display) const {
  const auto unproject = [&](double z) -> Eigen::Vector3d {
    scene_->SetDisplayPoint(display.x(), display.y(), z);
    scene_->DisplayToWorld();
    const double* w = scene_->GetWorldPoint();
    return Eigen::Vector3d(w[0], w[1], w[2]) / (w[3] != 0 ? w[3] : 1.0);
  };
  const Eigen::Vector3d near = unproject(0.0), dir = unproject(1.0) - near;
  // Closest points of the axis origin + t axis (unit) and the ray near + s dir.
  const Eigen::Vector3d w0 = origin - near;
  const double b = axis.dot(dir), c = dir.dot(dir), d = axis.dot(w0), e = dir.dot(w0);
  const double denom = c - b * b;  // |dir|^2 sin^2 of the angle between ray and axis
  if (denom <= 1e-8 * c) return std::nullopt;
  const double t = (b * e - c * d) / denom;
  Eigen::Vector2d check;
  if (!toDisplay(origin + t * axis, &check)) return std::nullopt;  // behind the eye
  return t;
}

void PoseGizmo::beginDrag(GizmoHandle h, double x, double y) {
  Drag d;
  d.handle = h;
  d.start = pose_;
  d.frame = frame();
  d.press = Eigen::Vector2d(x, y);
  const Eigen::Vector3d a = d.frame.axes.col(handleAxis(h));
  toDisplay(d.frame.origin, &d.centre);
  if (isTranslateHandle(h)) {
    // The mouse counts only along the axis's direction on screen; through the eye ray at
    // that point the axis parameter is exact under perspective, so the grabbed point stays
    // under the cursor.
    Eigen::Vector2d tip = d.centre;
    toDisplay(d.frame.origin + kGizmoArrowLength * d.frame.scale * a, &tip);
    d.lineOrigin = d.centre;
    const Eigen::Vector2d dir = tip - d.centre;
    d.lineDir = dir.norm() > 1e-9 ? Eigen::Vector2d(dir.normalized()) : Eigen::Vector2d(1, 0);
    const Eigen::Vector2d onLine =
        d.lineOrigin + (d.press - d.lineOrigin).dot(d.lineDir) * d.lineDir;
    d.t0 = axisParameter(d.frame.origin, a, onLine).value_or(0.0);
  } else {
    const Eigen::Vector2d v = d.press - d.centre;
    d.previousAngle = std::atan2(v.y(), v.x());
    // Counter-clockwise on screen (display y is up) is a positive turn about an axis pointing
    // at the viewer, a negative one about an axis pointing away.
    vtkCamera* camera = scene_->GetActiveCamera();
    Eigen::Vector3d towardsViewer;
    if (camera->GetParallelProjection()) {
      camera->GetDirectionOfProjection(towardsViewer.data());
      towardsViewer = -towardsViewer;
    } else {
      Eigen::Vector3d eye;
      camera->GetPosition(eye.data());
      towardsViewer = eye - d.frame.origin;
    }
    d.sign = a.dot(towardsViewer) >= 0 ? 1.0 : -1.0;
  }
  drag_ = d;
  setHighlighted(h);
}

const Eigen::Isometry3d& PoseGizmo::dragTo(double x, double y, bool steps) {
  if (!drag_) return pose_;
  Drag& d = *drag_;
  const int i = handleAxis(d.handle);
  const Eigen::Vector2d m(x, y);
  if (isTranslateHandle(d.handle)) {
    const Eigen::Vector2d onLine = d.lineOrigin + (m - d.lineOrigin).dot(d.lineDir) * d.lineDir;
    const auto t = axisParameter(d.frame.origin, d.frame.axes.col(i), onLine);
    if (!t) return pose_;  // towards the axis's vanishing point: keep the last pose
    // Near the vanishing point the parameter runs off to infinity.
    const double limit = 50.0 * d.frame.scale;
    double delta = std::clamp(*t - d.t0, -limit, limit);
    if (steps) delta = kTranslateStep * std::round(delta / kTranslateStep);
    Eigen::Vector3d step = Eigen::Vector3d::Zero();
    step[i] = delta;
    pose_ = d.start * Eigen::Translation3d(step);
  } else {
    const Eigen::Vector2d v = m - d.centre;
    if (v.norm() < 2.0 * pixelRatio_) return pose_;  // the angle is undefined at the centre
    const double onScreen = std::atan2(v.y(), v.x());
    // Accumulated in wrapped steps, so a drag may go round more than half a turn.
    d.sweptAngle += std::remainder(onScreen - d.previousAngle, 2.0 * M_PI);
    d.previousAngle = onScreen;
    Eigen::Vector3d axis = Eigen::Vector3d::Zero();
    axis[i] = 1;
    // About the pivot, in the model frame: x -> c + R (x - c).
    Eigen::Isometry3d turn = Eigen::Isometry3d::Identity();
    double angle = d.sign * d.sweptAngle;
    if (steps) angle = kRotateStep * std::round(angle / kRotateStep);
    turn.linear() = Eigen::AngleAxisd(angle, axis).toRotationMatrix();
    turn.translation() = pivot_ - turn.linear() * pivot_;
    pose_ = d.start * turn;
  }
  return pose_;
}

void PoseGizmo::endDrag() {
  drag_.reset();
}

void PoseGizmo::cancelDrag() {
  if (drag_) pose_ = drag_->start;
  drag_.reset();
}

}  // namespace gts::ui
