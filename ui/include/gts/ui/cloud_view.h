#pragma once
// The 3D view of the Inspector: a view's organized cloud as coloured points, the posed
// ground-truth and hypothesis meshes, the camera frustum, the table plane and axes, in a
// QVTKOpenGLNativeWidget. The initial camera looks through the sensor, so the picture lines up
// with the colour image; the user orbits with VTK's trackball camera. A left click without a
// drag picks: an instance or hypothesis mesh under the cursor, else the nearest cloud point.
// A pose gizmo on the selected instance (showPoseGizmo) lets the user drag its pose: a press
// on a handle drags the handle instead of orbiting.
//
// Everything that changes per frame of interaction (selection, styles, layers) only touches
// actor properties; the cloud is uploaded once per setBundle(), and mesh geometry once per
// mesh for as long as the mesh is alive.
#include <QVTKOpenGLNativeWidget.h>
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <QPoint>
#include <QPointF>
#include <memory>

#include "gts/ui/cloud_view_types.h"

class QKeyEvent;
class vtkRenderer;

namespace gts {
struct View;
namespace ui {

struct CandidateOverlay;
struct ViewBundle;
class CloudScene;
class PoseGizmo;

class CloudView : public QVTKOpenGLNativeWidget {
  Q_OBJECT
 public:
  explicit CloudView(QWidget* parent = nullptr);
  ~CloudView() override;

  // Shows a bundle (nullptr clears). A bundle for the same scene and view index as the last
  // one (a refresh after edits) keeps the camera and the selection; any other resets the
  // camera to the sensor's and clears the selection.
  void setBundle(std::shared_ptr<const ViewBundle> bundle);
  // Shows just a view's cloud and frustum (a bundle without meshes or hypotheses). The view
  // is copied (its images share their pixels), so it need not outlive the call.
  void setView(const View* view);
  const std::shared_ptr<const ViewBundle>& bundle() const;
  // Number of cloud points shown (the finite ones).
  int pointCount() const;

  void setColorMode(CloudColorMode mode);
  CloudColorMode colorMode() const;
  void setPointSize(double pixels);
  void setLayerVisible(SceneLayer layer, bool visible);
  bool isLayerVisible(SceneLayer layer) const;

  // Highlights an instance / hypothesis (-1: none) without emitting a signal.
  void setSelectedInstance(int index);
  int selectedInstance() const;
  void setSelectedHypothesis(int index);
  int selectedHypothesis() const;
  // The detector's candidate selected in the Hypotheses dock: its mesh and inlier lines.
  void setCandidate(std::shared_ptr<const CandidateOverlay> candidate);
  int candidateLineCount() const;  // 0 while none is shown

  // Back to the sensor: at the optical centre, looking along +z with image-up up, and the
  // projection of the intrinsics with the whole image fitted into the widget, centred (so a
  // pixel (u, v) appears at the widget centre + ((u, v) - image centre) * scale).
  void resetCamera();
  // Looks at an instance from the current viewing direction, close enough that it fills about
  // a third of the view; orbiting then turns around it.
  void focusInstance(int index);

  // What is under a widget position (logical pixels), without emitting anything.
  CloudPick pick(const QPoint& pos) const;
  // As pick(), then emits instancePicked / hypothesisPicked / pointPicked for the result.
  CloudPick pickAt(const QPoint& pos);
  // Where a camera-frame point appears in the widget (logical pixels) with the current camera.
  QPointF projectToWidget(const Eigen::Vector3d& point) const;

  // Renders now instead of on the next event-loop turn (setters coalesce their renders).
  void renderNow();
  // A render was asked for and has not happened yet.
  bool renderPending() const { return renderPending_; }

  // The OpenGL renderer of this machine ("llvmpipe (LLVM 15.0.6, 256 bits)", a GPU's name), and
  // whether it rasterises in software (Mesa's llvmpipe / softpipe / swrast: a remote desktop,
  // Xvfb, a machine without a GPU driver). There the 3D view renders without multisampling,
  // which halves a software frame (about 110 -> 60 ms for a 640x480 cloud); on a GPU it keeps
  // 4x multisampling, which costs nothing there and smooths the meshes' edges.
  static QString openGLRenderer();
  static bool softwareOpenGL();
  // Number of meshes whose VTK geometry is cached (for tests of the reuse across views).
  int cachedMeshCount() const;
  vtkRenderer* renderer() const;

  // Shows the pose gizmo at `pose` (model -> camera, metres) with handles sized to `size`
  // metres (the caller passes the model's diameter); hidePoseGizmo() removes it.
  //
  // The gizmo belongs to the instance selected when it is shown (select first, then show):
  // dragging moves that instance's mesh at once, and the handles turn about the centre of its
  // mesh's bounding box (the model origin when it has no mesh, or when nothing is selected,
  // in which case no mesh moves). Selecting another instance, or a bundle of another view,
  // hides it; a refresh of the same view keeps it, and showing it again only moves the
  // handles. The handles keep at least about 55 pixels of ring radius on screen.
  //
  // A press on a handle and a drag: arrows move along their axis by the mouse motion along the
  // arrow on screen (the grabbed point stays under the cursor), rings turn about their axis by
  // the angle the cursor sweeps around the centre on screen. The camera does not move. The
  // first motion emits poseDragStarted, each motion poseDragged, the release
  // poseDragFinished; a press and release without motion emits nothing and picks nothing.
  // Escape during a drag cancels it: the pose goes back to the start, poseDragged(start) is
  // emitted and poseDragFinished is not; the rest of that drag is ignored. Hiding the gizmo
  // or switching views during a drag cancels it the same way. While dragging, showPoseGizmo()
  // is ignored: the pose is the user's until the release.
  //
  // After a release the mesh stays at the dragged pose until the next setBundle() draws the
  // bundle's pose again.
  void showPoseGizmo(const Eigen::Isometry3d& pose, double size);
  void hidePoseGizmo();
  bool isPoseGizmoVisible() const;
  Eigen::Isometry3d poseGizmoPose() const;
  // For tests and scripted use: the widget position of a handle's grab point (centre of an
  // arrow tip, or a point on a ring). (-1, -1) while hidden, or for an arrow pointing almost
  // straight at the eye (hidden then, as its drag direction is undefined).
  using GizmoHandle = gts::ui::GizmoHandle;
  QPointF gizmoHandlePosition(GizmoHandle h) const;
  // True from the first motion of a handle drag until its release or cancel.
  bool isDraggingPose() const;

 Q_SIGNALS:
  void instancePicked(int index);
  void hypothesisPicked(int index);
  void pointPicked(const Eigen::Vector3d& point);
  void poseDragStarted(const Eigen::Isometry3d& start);
  void poseDragged(const Eigen::Isometry3d& pose);  // on every mouse move while dragging
  void poseDragFinished(const Eigen::Isometry3d& start, const Eigen::Isometry3d& end);

 protected:
  void mousePressEvent(QMouseEvent* event) override;
  void mouseMoveEvent(QMouseEvent* event) override;
  void mouseReleaseEvent(QMouseEvent* event) override;
  void mouseDoubleClickEvent(QMouseEvent* event) override;
  void resizeEvent(QResizeEvent* event) override;
  // Mouse and key events reach VTK's interactor from here, before the handlers above: the
  // gizmo takes the ones it uses here so the trackball never sees them.
  bool event(QEvent* event) override;

 private:
  void requestRender();
  // VTK display coordinates (device pixels, origin bottom-left) of a widget position.
  void toDisplay(const QPoint& pos, double* x, double* y) const;
  bool cameraAtSensor() const;
  // View angle and window centre that make the picture the sensor image, fitted.
  void applySensorProjection();
  // The gizmo's share of event(): true when it consumed the event.
  bool gizmoMouseEvent(QMouseEvent* event);
  bool gizmoKeyEvent(QKeyEvent* event);
  // Back to the start pose; restoreMesh false when the mesh is no longer the one dragged.
  void cancelPoseDrag(bool restoreMesh = true);
  void updateGizmoHover(const QPoint& pos);

  std::unique_ptr<CloudScene> scene_;
  bool renderPending_ = false;
  bool clickCandidate_ = false;  // left button down and not yet dragged
  QPoint pressPos_;

  std::unique_ptr<PoseGizmo> gizmo_;
  int gizmoInstance_ = -1;  // the instance the gizmo moves, -1: none
  // A press on a handle grabs it (gizmoGrabbed_); the first motion starts the drag proper
  // (gizmoDragging_). After a cancel the rest of the press is swallowed until the release.
  bool gizmoGrabbed_ = false, gizmoDragging_ = false, gizmoSwallow_ = false;
  QPoint gizmoPressPos_;
};

}  // namespace ui
}  // namespace gts
