#include "gts/ui/cloud_view.h"

#include <vtkCamera.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkInteractorStyleTrackballCamera.h>
#include <vtkObjectFactory.h>
#include <vtkRenderWindow.h>
#include <vtkRenderWindowInteractor.h>
#include <vtkRenderer.h>

#include <QMouseEvent>
#include <QOffscreenSurface>
#include <QOpenGLContext>
#include <QOpenGLFunctions>
#include <QTimer>
#include <algorithm>
#include <cmath>
#include <functional>

#include "gts/dataset/types.h"
#include "gts/ui/cloud_view_scene.h"
#include "gts/ui/pose_gizmo.h"
#include "gts/ui/view_bundle.h"

namespace gts::ui {
namespace {

// A press and release closer than this (logical pixels, Manhattan) is a click, not an orbit.
constexpr int kClickSlop = 4;
// Cloud points within this many device pixels of the cursor are candidates for a point pick.
constexpr double kPointPickTolerance = 4.0;

// VTK's trackball camera with the key bindings narrowed to 'r' (back to the sensor). The
// others VTK binds (w/s turn every actor to wireframe/surface, 3 stereo, e/q exit, f fly-to,
// p pick, j/t switch styles) would undo the view's own styling or mode.
class SensorTrackballStyle : public vtkInteractorStyleTrackballCamera {
 public:
  static SensorTrackballStyle* New();
  vtkTypeMacro(SensorTrackballStyle, vtkInteractorStyleTrackballCamera);
  std::function<void()> onReset;

  void OnChar() override {
    const char key = Interactor ? Interactor->GetKeyCode() : 0;
    if ((key == 'r' || key == 'R') && onReset) onReset();
  }
};
vtkStandardNewMacro(SensorTrackballStyle);

}  // namespace

CloudView::CloudView(QWidget* parent)
    : QVTKOpenGLNativeWidget(parent),
      scene_(std::make_unique<CloudScene>()),
      gizmo_(std::make_unique<PoseGizmo>(scene_->renderer())) {
  qRegisterMetaType<Eigen::Vector3d>();
  qRegisterMetaType<Eigen::Isometry3d>();
  auto window = vtkSmartPointer<vtkGenericOpenGLRenderWindow>::New();
  setRenderWindow(window);
  window->AddRenderer(scene_->renderer());
  // Multisampling doubles a frame in software GL (see softwareOpenGL()); a GPU keeps it.
  if (softwareOpenGL()) window->SetMultiSamples(0);
  // The gizmo's handles on a layer of their own, over the scene (see pose_gizmo.h).
  window->SetNumberOfLayers(2);
  window->AddRenderer(gizmo_->renderer());
  setMouseTracking(true);  // hovering highlights the handle under the cursor
  auto style = vtkSmartPointer<SensorTrackballStyle>::New();
  style->onReset = [this] { resetCamera(); };
  style->SetDefaultRenderer(scene_->renderer());
  window->GetInteractor()->SetInteractorStyle(style);
  setMinimumSize(320, 240);
  resetCamera();
}

CloudView::~CloudView() = default;

QString CloudView::openGLRenderer() {
  // Asked once, of a context of the default format on an offscreen surface: the views'
  // contexts do not exist yet when the first view is made.
  static const QString name = [] {
    QOffscreenSurface surface;
    surface.create();
    QOpenGLContext context;
    if (!context.create() || !context.makeCurrent(&surface)) return QString();
    const auto* text = reinterpret_cast<const char*>(context.functions()->glGetString(GL_RENDERER));
    QString result = text ? QString::fromLatin1(text) : QString();
    context.doneCurrent();
    return result;
  }();
  return name;
}

bool CloudView::softwareOpenGL() {
  const QString r = openGLRenderer().toLower();
  return r.contains("llvmpipe") || r.contains("softpipe") || r.contains("swrast") ||
         r.contains("software");
}

void CloudView::setBundle(std::shared_ptr<const ViewBundle> bundle) {
  // A refresh of the same view (labels edited, detector rerun) must not throw away the
  // user's orbit; a new view starts at its sensor.
  const bool sameView = scene_->setBundle(std::move(bundle));
  if (gizmo_->visible()) {
    // The gizmo belongs to an instance of this view: another view's indices name other
    // objects, so their meshes are left alone.
    if (!sameView) {
      if (gizmoDragging_) cancelPoseDrag(false);
      hidePoseGizmo();
    } else if (scene_->selectedInstance() != gizmoInstance_) {
      hidePoseGizmo();  // the instance is gone
    } else if (gizmoDragging_) {
      scene_->setDisplayPose(gizmoInstance_, gizmo_->pose());  // the new actor follows too
    }
  }
  if (sameView)
    requestRender();
  else
    resetCamera();
}

void CloudView::setView(const View* view) {
  if (!view) {
    setBundle(nullptr);
    return;
  }
  auto bundle = std::make_shared<ViewBundle>();
  bundle->view = std::make_shared<View>(*view);
  setBundle(std::move(bundle));
}

const std::shared_ptr<const ViewBundle>& CloudView::bundle() const {
  return scene_->bundle();
}
int CloudView::pointCount() const {
  return scene_->pointCount();
}
int CloudView::cachedMeshCount() const {
  return scene_->cachedMeshCount();
}
vtkRenderer* CloudView::renderer() const {
  return scene_->renderer();
}

void CloudView::setColorMode(CloudColorMode mode) {
  scene_->setColorMode(mode);
  requestRender();
}
CloudColorMode CloudView::colorMode() const {
  return scene_->colorMode();
}

void CloudView::setPointSize(double pixels) {
  scene_->setPointSize(pixels);
  requestRender();
}

void CloudView::setLayerVisible(SceneLayer layer, bool visible) {
  scene_->setLayerVisible(layer, visible);
  requestRender();
}
bool CloudView::isLayerVisible(SceneLayer layer) const {
  return scene_->layerVisible(layer);
}

void CloudView::setSelectedInstance(int index) {
  scene_->setSelectedInstance(index);
  if (gizmo_->visible() && scene_->selectedInstance() != gizmoInstance_) hidePoseGizmo();
  requestRender();
}
int CloudView::selectedInstance() const {
  return scene_->selectedInstance();
}

void CloudView::setSelectedHypothesis(int index) {
  scene_->setSelectedHypothesis(index);
  requestRender();
}
int CloudView::selectedHypothesis() const {
  return scene_->selectedHypothesis();
}

void CloudView::setCandidate(std::shared_ptr<const CandidateOverlay> candidate) {
  scene_->setCandidate(std::move(candidate));
  requestRender();
}

int CloudView::candidateLineCount() const {
  return scene_->candidateLineCount();
}

void CloudView::resetCamera() {
  vtkCamera* camera = renderer()->GetActiveCamera();
  camera->SetPosition(0, 0, 0);
  // The focal point only sets where orbiting turns around: the middle of the cloud.
  camera->SetFocalPoint(0, 0, scene_->medianDepth());
  camera->SetViewUp(0, -1, 0);  // image y is down
  applySensorProjection();
  renderer()->ResetCameraClippingRange();
  requestRender();
}

void CloudView::applySensorProjection() {
  const auto& b = scene_->bundle();
  const CameraIntrinsics k = b && b->view ? b->view->intrinsics : CameraIntrinsics{};
  const double W = std::max(1, width()), H = std::max(1, height());
  // The whole image fits the widget: its height spans the widget's when the widget is wider
  // than the image, else its width spans the widget's (VTK's horizontal view angle).
  const bool fitHeight = W / H >= double(k.width) / k.height;
  vtkCamera* camera = renderer()->GetActiveCamera();
  camera->SetUseHorizontalViewAngle(!fitHeight);
  camera->SetViewAngle(2.0 * std::atan(fitHeight ? 0.5 * k.height / k.fy : 0.5 * k.width / k.fx) *
                       180.0 / M_PI);
  // VTK centres the projection on the optical axis; the sensor's principal point is off the
  // image centre by (cx - (w-1)/2, cy - (h-1)/2) pixels. Shifting the window centre by that
  // offset, converted to normalized device units (s widget pixels per image pixel, W/2 and
  // H/2 widget pixels per unit), puts every pixel where it is in the image. Non-square
  // pixels (fx != fy) are approximated by the fitted axis's focal length.
  const double s = fitHeight ? H / k.height : W / k.width;
  const double wx = (0.5 * (k.width - 1) - k.cx) * s * 2.0 / W;
  const double wy = (k.cy - 0.5 * (k.height - 1)) * s * 2.0 / H;
  camera->SetWindowCenter(wx, wy);
}

bool CloudView::cameraAtSensor() const {
  vtkCamera* camera = renderer()->GetActiveCamera();
  const double* p = camera->GetPosition();
  const double* d = camera->GetDirectionOfProjection();
  const double* up = camera->GetViewUp();
  return std::abs(p[0]) + std::abs(p[1]) + std::abs(p[2]) < 1e-9 && d[2] > 1 - 1e-9 &&
         up[1] < -1 + 1e-9;
}

void CloudView::focusInstance(int index) {
  Eigen::Vector3d centre;
  double radius = 0;
  if (!scene_->instanceSphere(index, &centre, &radius)) return;
  vtkCamera* camera = renderer()->GetActiveCamera();
  Eigen::Vector3d dir;
  camera->GetDirectionOfProjection(dir.data());
  // A sphere of radius r fills the view height at r / sin(angle / 2); three times that leaves
  // the object about a third of the view.
  const double halfAngle = 0.5 * camera->GetViewAngle() * M_PI / 180.0;
  const double distance = 3.0 * radius / std::sin(halfAngle);
  const Eigen::Vector3d eye = centre - distance * dir;
  camera->SetWindowCenter(0, 0);  // the principal-point shift only makes sense at the sensor
  camera->SetFocalPoint(centre.data());
  camera->SetPosition(eye.data());
  camera->OrthogonalizeViewUp();
  renderer()->ResetCameraClippingRange();
  requestRender();
}

void CloudView::toDisplay(const QPoint& pos, double* x, double* y) const {
  // Pixel centres: logical pixel (x, y) covers device pixels from x * dpr, and VTK's display
  // y grows upwards from the bottom edge.
  const double dpr = devicePixelRatioF();
  const int deviceHeight = renderWindow()->GetSize()[1];
  *x = (pos.x() + 0.5) * dpr;
  *y = deviceHeight - (pos.y() + 0.5) * dpr;
}

CloudPick CloudView::pick(const QPoint& pos) const {
  double x = 0, y = 0;
  toDisplay(pos, &x, &y);
  return scene_->pick(x, y, kPointPickTolerance);
}

CloudPick CloudView::pickAt(const QPoint& pos) {
  const CloudPick result = pick(pos);
  switch (result.kind) {
    case CloudPick::Kind::Instance:
      Q_EMIT instancePicked(result.index);
      break;
    case CloudPick::Kind::Hypothesis:
      Q_EMIT hypothesisPicked(result.index);
      break;
    case CloudPick::Kind::Point:
      Q_EMIT pointPicked(result.point);
      break;
    case CloudPick::Kind::None:
      break;
  }
  return result;
}

QPointF CloudView::projectToWidget(const Eigen::Vector3d& point) const {
  vtkRenderer* r = renderer();
  r->SetWorldPoint(point.x(), point.y(), point.z(), 1.0);
  r->WorldToDisplay();
  const double* d = r->GetDisplayPoint();
  const double dpr = devicePixelRatioF();
  const int deviceHeight = renderWindow()->GetSize()[1];
  return QPointF(d[0] / dpr - 0.5, (deviceHeight - d[1]) / dpr - 0.5);
}

void CloudView::requestRender() {
  // Setters often come in bursts (new bundle, then selection, then layers): one render for
  // the burst, on the next turn of the event loop.
  if (renderPending_) return;
  renderPending_ = true;
  QTimer::singleShot(0, this, [this] {
    if (renderPending_) renderNow();
  });
}

void CloudView::renderNow() {
  renderPending_ = false;
  renderWindow()->Render();
  update();
}

void CloudView::mousePressEvent(QMouseEvent* event) {
  if (event->button() == Qt::LeftButton) {
    clickCandidate_ = true;
    pressPos_ = event->pos();
  }
  QVTKOpenGLNativeWidget::mousePressEvent(event);
}

void CloudView::mouseMoveEvent(QMouseEvent* event) {
  if (clickCandidate_ && (event->pos() - pressPos_).manhattanLength() > kClickSlop)
    clickCandidate_ = false;  // an orbit, not a click
  QVTKOpenGLNativeWidget::mouseMoveEvent(event);
}

void CloudView::mouseReleaseEvent(QMouseEvent* event) {
  QVTKOpenGLNativeWidget::mouseReleaseEvent(event);
  if (event->button() != Qt::LeftButton || !clickCandidate_) return;
  clickCandidate_ = false;
  if ((event->pos() - pressPos_).manhattanLength() <= kClickSlop) pickAt(event->pos());
}

void CloudView::mouseDoubleClickEvent(QMouseEvent* event) {
  // The first click of the pair already picked; the second brings the instance into focus.
  clickCandidate_ = false;
  if (event->button() == Qt::LeftButton) {
    const CloudPick p = pick(event->pos());
    if (p.kind == CloudPick::Kind::Instance) focusInstance(p.index);
  }
  QVTKOpenGLNativeWidget::mouseDoubleClickEvent(event);
}

void CloudView::resizeEvent(QResizeEvent* event) {
  QVTKOpenGLNativeWidget::resizeEvent(event);
  // Which image side fits and the principal-point shift depend on the aspect ratio.
  if (cameraAtSensor()) applySensorProjection();
}

}  // namespace gts::ui
