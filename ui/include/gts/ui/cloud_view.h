#pragma once
// The 3D view of the Inspector: a view's organized cloud as coloured points, the posed
// ground-truth and hypothesis meshes, the camera frustum, the table plane and axes, in a
// QVTKOpenGLNativeWidget. The initial camera looks through the sensor, so the picture lines up
// with the colour image; the user orbits with VTK's trackball camera. A left click without a
// drag picks: an instance or hypothesis mesh under the cursor, else the nearest cloud point.
//
// Everything that changes per frame of interaction (selection, styles, layers) only touches
// actor properties; the cloud is uploaded once per setBundle(), and mesh geometry once per
// mesh for as long as the mesh is alive.
#include <QVTKOpenGLNativeWidget.h>
#include <Eigen/Core>
#include <QPoint>
#include <QPointF>
#include <memory>

#include "gts/ui/cloud_view_types.h"

class vtkRenderer;

namespace gts {
struct View;
namespace ui {

struct ViewBundle;
class CloudScene;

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
  // Number of meshes whose VTK geometry is cached (for tests of the reuse across views).
  int cachedMeshCount() const;
  vtkRenderer* renderer() const;

 Q_SIGNALS:
  void instancePicked(int index);
  void hypothesisPicked(int index);
  void pointPicked(const Eigen::Vector3d& point);

 protected:
  void mousePressEvent(QMouseEvent* event) override;
  void mouseMoveEvent(QMouseEvent* event) override;
  void mouseReleaseEvent(QMouseEvent* event) override;
  void mouseDoubleClickEvent(QMouseEvent* event) override;
  void resizeEvent(QResizeEvent* event) override;

 private:
  void requestRender();
  // VTK display coordinates (device pixels, origin bottom-left) of a widget position.
  void toDisplay(const QPoint& pos, double* x, double* y) const;
  bool cameraAtSensor() const;
  // View angle and window centre that make the picture the sensor image, fitted.
  void applySensorProjection();

  std::unique_ptr<CloudScene> scene_;
  bool renderPending_ = false;
  bool clickCandidate_ = false;  // left button down and not yet dragged
  QPoint pressPos_;
};

}  // namespace ui
}  // namespace gts
