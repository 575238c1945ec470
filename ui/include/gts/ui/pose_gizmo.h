#pragma once
// Internal to CloudView: the pose gizmo's VTK actors, hit testing and drag arithmetic,
// independent of Qt. Three arrows (translate along the object's own x, y, z) and three rings
// (rotate about them) centred on a pivot fixed in the object's frame.
//
// The handles live in their own renderer, meant for layer 1 of the scene's render window: a
// layer clears the depth buffer before drawing, so the handles stay on top of the meshes and
// the cloud, and the scene's picker and camera clipping never see them. That renderer follows
// the scene camera (copied just before each render) with its own clipping range.
//
// Everything here is in VTK display coordinates (device pixels, origin bottom-left) and
// projects with the scene renderer, so hit testing between renders uses exactly the camera
// the next render will.
#include <vtkSmartPointer.h>
#include <Eigen/Geometry>
#include <array>
#include <optional>
#include <vector>

#include "gts/ui/cloud_view_types.h"

class vtkActor;
class vtkMatrix4x4;
class vtkRenderer;

namespace gts::ui {

// Handle geometry in units of the gizmo size (the caller passes the model's diameter, so the
// rings just clear a convex object and the arrow tips poke out beyond the rings).
constexpr double kGizmoArrowLength = 0.85;  // pivot to the arrow's tip end
constexpr double kGizmoTipLength = 0.16;
constexpr double kGizmoTipRadius = 0.05;
constexpr double kGizmoRingRadius = 0.6;
// Far away the handles would shrink to a few pixels: the size grows so that the rings keep
// at least this radius on screen (logical pixels).
constexpr double kGizmoMinRingPixels = 55.0;

class PoseGizmo {
 public:
  // `scene` is the renderer whose camera the handles follow.
  explicit PoseGizmo(vtkRenderer* scene);
  ~PoseGizmo();
  PoseGizmo(const PoseGizmo&) = delete;
  PoseGizmo& operator=(const PoseGizmo&) = delete;

  vtkRenderer* renderer() const;

  // Shows the handles at `pose` (model -> camera) around `pivot` (model frame), `size` metres.
  void show(const Eigen::Isometry3d& pose, double size, const Eigen::Vector3d& pivot);
  void hide();
  bool visible() const { return visible_; }
  const Eigen::Isometry3d& pose() const { return pose_; }
  // Device pixels per logical pixel: grab tolerances and the minimum size are in logical pixels.
  void setPixelRatio(double ratio) { pixelRatio_ = ratio > 0 ? ratio : 1.0; }

  // The handle under a display position, if any (nothing while hidden).
  std::optional<GizmoHandle> handleAt(double x, double y) const;
  // Display position of a handle's grab point: the middle of an arrow's tip, or the point of a
  // ring farthest from the centre on screen where no other handle is nearer. Nothing when
  // hidden, or when the handle cannot be grabbed (an arrow pointing at the eye).
  std::optional<Eigen::Vector2d> grabPoint(GizmoHandle h) const;
  // Hover / active highlight; true when it changed (a render is due).
  bool setHighlighted(std::optional<GizmoHandle> h);

  // Dragging: begin at the press position, then each move returns the new pose (also shown).
  void beginDrag(GizmoHandle h, double x, double y);
  // With `steps` (Ctrl held) the move is whole millimetres, the turn whole degrees, counted
  // from where the drag began.
  const Eigen::Isometry3d& dragTo(double x, double y, bool steps = false);
  static constexpr double kTranslateStep = 0.001;                        // 1 mm
  static constexpr double kRotateStep = 3.14159265358979323846 / 180.0;  // 1 degree
  bool dragging() const { return drag_.has_value(); }
  const Eigen::Isometry3d& dragStart() const { return drag_ ? drag_->start : pose_; }
  void endDrag();     // keeps the pose reached
  void cancelDrag();  // back to the start pose

 private:
  // Pivot, axes and metric size of the handles with the current camera.
  struct Frame {
    Eigen::Vector3d origin;
    Eigen::Matrix3d axes;
    double scale = 1;
  };
  // The handles' outlines on screen: an arrow as its shaft-and-tip segment, a ring as a closed
  // polyline; points behind the eye are dropped (their segments too).
  struct Screen {
    std::array<std::vector<Eigen::Vector2d>, 6> lines;
    std::array<std::vector<bool>, 6> valid;
    std::array<bool, 6> usable{};
    Eigen::Vector2d centre = Eigen::Vector2d::Zero();
    double tipRadius = 0;  // of the arrow cones, pixels
  };
  struct Drag {
    GizmoHandle handle;
    Eigen::Isometry3d start;
    Frame frame;                          // at the press
    Eigen::Vector2d press;                // display position of the press
    Eigen::Vector2d centre;               // rotation: the pivot on screen
    Eigen::Vector2d lineOrigin, lineDir;  // translation: the axis on screen (unit direction)
    double t0 = 0;                        // translation: axis parameter under the press
    double previousAngle = 0, sweptAngle = 0, sign = 1;  // rotation
  };

  Frame frame() const;
  Screen project() const;
  std::optional<GizmoHandle> handleAt(const Screen& s, const Eigen::Vector2d& m) const;
  bool toDisplay(const Eigen::Vector3d& world, Eigen::Vector2d* display) const;
  // Axis parameter of the point of the line origin + t axis nearest the eye ray through a
  // display position; nothing when that ray runs along the axis or meets it behind the eye.
  std::optional<double> axisParameter(const Eigen::Vector3d& origin, const Eigen::Vector3d& axis,
                                      const Eigen::Vector2d& display) const;
  bool arrowUsable(const Frame& f, int axis) const;
  double pixelsPerMetre(const Eigen::Vector3d& at) const;
  void applyPose(const Eigen::Isometry3d& pose);
  // Before each overlay render: the scene camera, the handle matrix and which arrows show.
  void prepareRender();
  void restyle();

  vtkRenderer* scene_;
  vtkSmartPointer<vtkRenderer> overlay_;
  vtkSmartPointer<vtkMatrix4x4> matrix_;  // shared by every handle actor
  std::array<vtkSmartPointer<vtkActor>, 3> shafts_, tips_, rings_;
  vtkSmartPointer<vtkActor> centre_;
  unsigned long observer_ = 0;
  Eigen::Isometry3d pose_ = Eigen::Isometry3d::Identity();
  Eigen::Vector3d pivot_ = Eigen::Vector3d::Zero();
  double size_ = 0.1;
  double pixelRatio_ = 1.0;
  bool visible_ = false;
  std::optional<GizmoHandle> highlighted_;
  std::optional<Drag> drag_;
};

}  // namespace gts::ui
