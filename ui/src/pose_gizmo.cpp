#include "gts/ui/pose_gizmo.h"

#include <vtkActor.h>
#include <vtkCallbackCommand.h>
#include <vtkCamera.h>
#include <vtkConeSource.h>
#include <vtkLineSource.h>
#include <vtkMatrix4x4.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRegularPolygonSource.h>
#include <vtkRenderer.h>
#include <vtkSphereSource.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace gts::ui {
namespace {

// Handles are grabbed within this many logical pixels of their outline: the lines are drawn
// a few pixels wide and a hand is not that precise.
constexpr double kGrabPixels = 8.0;
// Arrows are grabbed from this fraction of their length on: near the pivot all three meet.
constexpr double kGrabFrom = 0.25;
// An arrow within about 14 degrees of the line of sight is a dot on screen whose direction,
// and so the drag, is ill-defined: it is hidden and cannot be grabbed.
constexpr double kArrowMaxAlignment = 0.97;
constexpr int kRingSegments = 96;

const double kAxisColor[3][3] = {{0.90, 0.24, 0.20}, {0.27, 0.82, 0.31}, {0.27, 0.47, 1.0}};
const double kHighlight[3] = {1.0, 0.86, 0.27};  // the hovered or dragged handle

vtkSmartPointer<vtkActor> actorOf(vtkAlgorithm* source, vtkMatrix4x4* matrix) {
  auto mapper = vtkSmartPointer<vtkPolyDataMapper>::New();
  mapper->SetInputConnection(source->GetOutputPort());
  mapper->ScalarVisibilityOff();
  auto actor = vtkSmartPointer<vtkActor>::New();
  actor->SetMapper(mapper);
  actor->SetUserMatrix(matrix);
  actor->PickableOff();  // hit testing is done on screen, see handleAt()
  actor->VisibilityOff();
  return actor;
}

double distanceToSegment(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                         const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

}  // namespace

PoseGizmo::PoseGizmo(vtkRenderer* scene) : scene_(scene) {
  overlay_ = vtkSmartPointer<vtkRenderer>::New();
  overlay_->SetLayer(1);        // its own depth buffer, drawn over the scene, see the header
  overlay_->InteractiveOff();   // the trackball style keeps driving the scene renderer
  overlay_->GetActiveCamera();  // created now, so Render() never resets it to its props
  matrix_ = vtkSmartPointer<vtkMatrix4x4>::New();

  // Geometry of a gizmo of size 1 in its own frame (pivot at the origin, object axes); the
  // shared matrix poses and scales all of it, so moving or resizing never rebuilds geometry.
  const double shaftEnd = kGizmoArrowLength - kGizmoTipLength;
  for (int i = 0; i < 3; ++i) {
    Eigen::Vector3d axis = Eigen::Vector3d::Zero();
    axis[i] = 1;
    auto line = vtkSmartPointer<vtkLineSource>::New();
    line->SetPoint1(0, 0, 0);
    line->SetPoint2((shaftEnd * axis).eval().data());
    shafts_[i] = actorOf(line, matrix_);
    shafts_[i]->GetProperty()->LightingOff();

    auto cone = vtkSmartPointer<vtkConeSource>::New();
    cone->SetCenter(((kGizmoArrowLength - 0.5 * kGizmoTipLength) * axis).eval().data());
    cone->SetDirection(axis.data());
    cone->SetHeight(kGizmoTipLength);
    cone->SetRadius(kGizmoTipRadius);
    cone->SetResolution(24);
    tips_[i] = actorOf(cone, matrix_);
    // Lit, so the cone reads as a solid tip, with enough ambient light that its shadowed side
    // keeps the axis colour.
    tips_[i]->GetProperty()->SetAmbient(0.4);
    tips_[i]->GetProperty()->SetDiffuse(0.7);

    auto ring = vtkSmartPointer<vtkRegularPolygonSource>::New();
    ring->SetNormal(axis.data());
    ring->SetRadius(kGizmoRingRadius);
    ring->SetNumberOfSides(kRingSegments);
    ring->GeneratePolygonOff();
    ring->GeneratePolylineOn();
    rings_[i] = actorOf(ring, matrix_);
    rings_[i]->GetProperty()->LightingOff();
    for (vtkActor* a : {shafts_[i].Get(), tips_[i].Get(), rings_[i].Get()})
      overlay_->AddActor(a);
  }
  auto sphere = vtkSmartPointer<vtkSphereSource>::New();
  sphere->SetRadius(0.025);
  centre_ = actorOf(sphere, matrix_);
  centre_->GetProperty()->SetColor(0.95, 0.95, 0.95);
  centre_->GetProperty()->SetAmbient(0.4);
  overlay_->AddActor(centre_);

  auto callback = vtkSmartPointer<vtkCallbackCommand>::New();
  callback->SetClientData(this);
  callback->SetCallback([](vtkObject*, unsigned long, void* self, void*) {
    static_cast<PoseGizmo*>(self)->prepareRender();
  });
  observer_ = overlay_->AddObserver(vtkCommand::StartEvent, callback);
  restyle();
}

PoseGizmo::~PoseGizmo() {
  // The render window keeps the overlay renderer alive after the gizmo; its callback points here.
  overlay_->RemoveObserver(observer_);
}

vtkRenderer* PoseGizmo::renderer() const {
  return overlay_;
}

void PoseGizmo::show(const Eigen::Isometry3d& pose, double size, const Eigen::Vector3d& pivot) {
  pose_ = pose;
  size_ = std::max(size, 1e-3);
  pivot_ = pivot;
  visible_ = true;
}

void PoseGizmo::hide() {
  visible_ = false;
  drag_.reset();
  highlighted_.reset();
  restyle();
  for (int i = 0; i < 3; ++i)
    for (vtkActor* a : {shafts_[i].Get(), tips_[i].Get(), rings_[i].Get()})
      a->VisibilityOff();
  centre_->VisibilityOff();
}

bool PoseGizmo::setHighlighted(std::optional<GizmoHandle> h) {
  if (h == highlighted_) return false;
  highlighted_ = h;
  restyle();
  return true;
}

void PoseGizmo::restyle() {
  for (int i = 0; i < 3; ++i) {
    const bool arrowLit = highlighted_ == GizmoHandle(i);
    const bool ringLit = highlighted_ == GizmoHandle(3 + i);
    const double* arrowColor = arrowLit ? kHighlight : kAxisColor[i];
    shafts_[i]->GetProperty()->SetColor(arrowColor[0], arrowColor[1], arrowColor[2]);
    tips_[i]->GetProperty()->SetColor(arrowColor[0], arrowColor[1], arrowColor[2]);
    shafts_[i]->GetProperty()->SetLineWidth(arrowLit ? 5.0f : 3.0f);
    const double* ringColor = ringLit ? kHighlight : kAxisColor[i];
    rings_[i]->GetProperty()->SetColor(ringColor[0], ringColor[1], ringColor[2]);
    rings_[i]->GetProperty()->SetLineWidth(ringLit ? 5.0f : 3.0f);
  }
}

double PoseGizmo::pixelsPerMetre(const Eigen::Vector3d& at) const {
  vtkCamera* camera = scene_->GetActiveCamera();
  const int* size = scene_->GetSize();
  const double span = camera->GetUseHorizontalViewAngle() ? size[0] : size[1];
  if (camera->GetParallelProjection())
    return span / (2.0 * std::max(1e-9, camera->GetParallelScale()));
  Eigen::Vector3d eye, dop;
  camera->GetPosition(eye.data());
  camera->GetDirectionOfProjection(dop.data());
  const double depth = (at - eye).dot(dop);
  if (depth <= 1e-6) return 0;
  return span / (2.0 * depth * std::tan(0.5 * camera->GetViewAngle() * M_PI / 180.0));
}

PoseGizmo::Frame PoseGizmo::frame() const {
  Frame f;
  f.axes = pose_.linear();
  f.origin = pose_ * pivot_;
  f.scale = size_;
  const double ppm = pixelsPerMetre(f.origin);
  if (ppm > 0)
    f.scale = std::max(size_, kGizmoMinRingPixels * pixelRatio_ / (kGizmoRingRadius * ppm));
  return f;
}

bool PoseGizmo::arrowUsable(const Frame& f, int axis) const {
  vtkCamera* camera = scene_->GetActiveCamera();
  Eigen::Vector3d sight;
  if (camera->GetParallelProjection()) {
    camera->GetDirectionOfProjection(sight.data());
  } else {
    Eigen::Vector3d eye;
    camera->GetPosition(eye.data());
    sight = (f.origin - eye).normalized();
  }
  return std::abs(f.axes.col(axis).dot(sight)) < kArrowMaxAlignment;
}

bool PoseGizmo::toDisplay(const Eigen::Vector3d& world, Eigen::Vector2d* display) const {
  vtkCamera* camera = scene_->GetActiveCamera();
  if (!camera->GetParallelProjection()) {
    // Behind the eye the projection mirrors points into the picture.
    Eigen::Vector3d eye, dop;
    camera->GetPosition(eye.data());
    camera->GetDirectionOfProjection(dop.data());
    if ((world - eye).dot(dop) <= 1e-6) return false;
  }
  scene_->SetWorldPoint(world.x(), world.y(), world.z(), 1.0);
  scene_->WorldToDisplay();
  const double* d = scene_->GetDisplayPoint();
  *display = Eigen::Vector2d(d[0], d[1]);
  return true;
}

PoseGizmo::Screen PoseGizmo::project() const {
  Screen s;
  const Frame f = frame();
  const bool centreOk = toDisplay(f.origin, &s.centre);
  const double ppm = pixelsPerMetre(f.origin);
  s.tipRadius = kGizmoTipRadius * f.scale * ppm;
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d a = f.axes.col(i);
    Eigen::Vector2d p0, p1;
    const bool ok = toDisplay(f.origin + kGrabFrom * kGizmoArrowLength * f.scale * a, &p0) &&
                    toDisplay(f.origin + kGizmoArrowLength * f.scale * a, &p1);
    s.lines[i] = {p0, p1};
    s.valid[i] = {ok, ok};
    s.usable[i] = centreOk && ok && arrowUsable(f, i);

    const Eigen::Vector3d u = f.axes.col((i + 1) % 3), v = f.axes.col((i + 2) % 3);
    bool any = false;
    for (int k = 0; k < kRingSegments; ++k) {
      const double th = 2.0 * M_PI * k / kRingSegments;
      Eigen::Vector2d p = Eigen::Vector2d::Zero();
      const bool pointOk = toDisplay(
          f.origin + kGizmoRingRadius * f.scale * (std::cos(th) * u + std::sin(th) * v), &p);
      s.lines[3 + i].push_back(p);
      s.valid[3 + i].push_back(pointOk);
      any = any || pointOk;
    }
    s.usable[3 + i] = centreOk && any;
  }
  return s;
}

std::optional<GizmoHandle> PoseGizmo::handleAt(const Screen& s, const Eigen::Vector2d& m) const {
  const double tol = kGrabPixels * pixelRatio_;
  std::optional<GizmoHandle> result;
  double best = std::numeric_limits<double>::infinity();
  for (int h = 0; h < 6; ++h) {
    if (!s.usable[h]) continue;
    const auto& line = s.lines[h];
    const auto& valid = s.valid[h];
    const int n = int(line.size());
    const bool closed = h >= 3;
    double d = std::numeric_limits<double>::infinity();
    for (int k = 0; k + 1 < n || (closed && k < n); ++k) {
      const int next = (k + 1) % n;
      if (valid[k] && valid[next]) d = std::min(d, distanceToSegment(m, line[k], line[next]));
    }
    // Arrows: the tip's cone may be wider than the tolerance, and where an arrow crosses a
    // ring the arrow wins, as its line is the thinner target.
    const bool arrow = h < 3;
    const double limit = arrow ? std::max(tol, s.tipRadius + 2 * pixelRatio_) : tol;
    const double score = d - (arrow ? 2 * pixelRatio_ : 0);
    if (d <= limit && score < best) {
      best = score;
      result = GizmoHandle(h);
    }
  }
  return result;
}

std::optional<GizmoHandle> PoseGizmo::handleAt(double x, double y) const {
  if (!visible_) return std::nullopt;
  return handleAt(project(), Eigen::Vector2d(x, y));
}

std::optional<Eigen::Vector2d> PoseGizmo::grabPoint(GizmoHandle h) const {
  if (!visible_) return std::nullopt;
  const Screen s = project();
  const int i = int(h);
  if (!s.usable[i]) return std::nullopt;
  if (isTranslateHandle(h)) {
    const Frame f = frame();
    Eigen::Vector2d p;
    const double along = kGizmoArrowLength - 0.5 * kGizmoTipLength;
    if (!toDisplay(f.origin + along * f.scale * f.axes.col(i), &p)) return std::nullopt;
    return p;
  }
  // The ring point farthest from the centre on screen is where the swept angle is best
  // defined; points where another handle would win (crossings) are skipped.
  std::optional<Eigen::Vector2d> best;
  double bestDistance = -1;
  for (std::size_t k = 0; k < s.lines[i].size(); ++k) {
    const Eigen::Vector2d& p = s.lines[i][k];
    const double d = (p - s.centre).norm();
    if (s.valid[i][k] && d > bestDistance && handleAt(s, p) == h) {
      best = p;
      bestDistance = d;
    }
  }
  return best;
}

void PoseGizmo::prepareRender() {
  for (int i = 0; i < 3; ++i)
    for (vtkActor* a : {shafts_[i].Get(), tips_[i].Get(), rings_[i].Get()})
      a->SetVisibility(visible_);
  centre_->SetVisibility(visible_);
  if (!visible_) return;

  // The scene camera's view; the clipping range is the overlay's own, fitted to the handles.
  vtkCamera* from = scene_->GetActiveCamera();
  vtkCamera* to = overlay_->GetActiveCamera();
  to->SetPosition(from->GetPosition());
  to->SetFocalPoint(from->GetFocalPoint());
  to->SetViewUp(from->GetViewUp());
  to->SetViewAngle(from->GetViewAngle());
  to->SetUseHorizontalViewAngle(from->GetUseHorizontalViewAngle());
  const double* wc = from->GetWindowCenter();
  to->SetWindowCenter(wc[0], wc[1]);
  to->SetParallelProjection(from->GetParallelProjection());
  to->SetParallelScale(from->GetParallelScale());

  const Frame f = frame();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c)
      matrix_->SetElement(r, c, f.scale * f.axes(r, c));
    matrix_->SetElement(r, 3, f.origin[r]);
  }
  matrix_->Modified();
  for (int i = 0; i < 3; ++i) {
    const bool usable = arrowUsable(f, i);
    shafts_[i]->SetVisibility(usable);
    tips_[i]->SetVisibility(usable);
  }
  overlay_->ResetCameraClippingRange();
}

}  // namespace gts::ui
