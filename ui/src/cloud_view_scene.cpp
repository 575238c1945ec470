#include "gts/ui/cloud_view_scene.h"

#include <vtkActor.h>
#include <vtkCallbackCommand.h>
#include <vtkCamera.h>
#include <vtkCellPicker.h>
#include <vtkMatrix4x4.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>

#include <QColor>

#include "gts/ui/object_palette.h"
#include "gts/ui/view_bundle.h"

namespace gts::ui {
namespace {

void setColor(vtkProperty* p, const QColor& c) {
  p->SetColor(c.redF(), c.greenF(), c.blueF());
}

// Halfway to grey: "ignore" objects stay recognisable by hue but recede.
QColor desaturated(const QColor& c) {
  return QColor((c.red() + 128) / 2, (c.green() + 128) / 2, (c.blue() + 128) / 2);
}

vtkSmartPointer<vtkActor> lineActor(vtkPolyData* geometry, const QColor& color, double width) {
  auto mapper = vtkSmartPointer<vtkPolyDataMapper>::New();
  mapper->SetInputData(geometry);
  mapper->ScalarVisibilityOff();
  auto actor = vtkSmartPointer<vtkActor>::New();
  actor->SetMapper(mapper);
  actor->GetProperty()->LightingOff();  // guides keep their colour from every side
  actor->GetProperty()->SetLineWidth(float(width));
  setColor(actor->GetProperty(), color);
  actor->PickableOff();
  return actor;
}

// x, y, z as red, green, blue lines of unit length (scaled through the actor).
vtkSmartPointer<vtkActor> axesActor() {
  auto actor = lineActor(axesGeometry(), Qt::white, 3);
  actor->GetMapper()->ScalarVisibilityOn();
  return actor;
}

QColor statusColor(HypothesisStatus s) {
  switch (s) {
    case HypothesisStatus::TruePositive:
      return truePositiveColor();
    case HypothesisStatus::FalsePositive:
      return falsePositiveColor();
    case HypothesisStatus::Ignored:
    case HypothesisStatus::NotDeclared:
      break;
  }
  return QColor(165, 165, 165);
}

}  // namespace

CloudScene::CloudScene() {
  layers_.fill(true);
  renderer_ = vtkSmartPointer<vtkRenderer>::New();
  renderer_->SetBackground(0.12, 0.13, 0.15);
  renderer_->SetBackground2(0.24, 0.26, 0.30);
  renderer_->GradientBackgroundOn();
  // The frustum's apex sits at the eye, so the near plane would be pulled to 1/1000 of the far
  // plane. Depth-unit offsets (the lines' coincident-topology offset below) scale with
  // z^2 / near: at 1 % of the far plane they stay at millimetres at 1 m instead of centimetres.
  renderer_->SetNearClippingPlaneTolerance(0.01);

  // Wireframes and outlines lie on the mesh surfaces. VTK applies its coincident-topology
  // offsets (lines a few depth units in front of surfaces) only in the PolygonOffset mode, a
  // process-wide setting; enabling it only turns those offsets on.
  vtkMapper::SetResolveCoincidentTopologyToPolygonOffset();

  auto mapper = vtkSmartPointer<vtkPolyDataMapper>::New();
  mapper->SetInputData(cloud_.polyData());
  mapper->SetScalarModeToUsePointData();
  mapper->SetColorModeToDirectScalars();
  // The mode's default pulls points in front of surfaces by a depth-unit offset, which near
  // the sensor amounts to centimetres and would hide the meshes; the cloud keeps its depth.
  double globalPointOffset = 0;
  vtkMapper::GetResolveCoincidentTopologyPointOffsetParameter(globalPointOffset);
  mapper->SetRelativeCoincidentTopologyPointOffsetParameter(-globalPointOffset);
  // Points carry no normals: lighting would only darken the measured colours.
  cloudActor_ = vtkSmartPointer<vtkActor>::New();
  cloudActor_->SetMapper(mapper);
  cloudActor_->GetProperty()->LightingOff();
  cloudActor_->GetProperty()->SetPointSize(2);
  cloudActor_->PickableOff();  // cloud picks search the points directly, see pick()
  renderer_->AddActor(cloudActor_);

  auto empty = vtkSmartPointer<vtkPolyData>::New();
  frustum_ = lineActor(empty, QColor(255, 215, 110), 1.5);
  table_ = lineActor(empty, QColor(110, 160, 255), 1);
  table_->GetProperty()->SetOpacity(0.28);
  renderer_->AddActor(frustum_);
  renderer_->AddActor(table_);
  cameraAxes_ = axesActor();
  cameraAxes_->SetScale(0.1);
  selectionAxes_ = axesActor();
  renderer_->AddActor(cameraAxes_);
  renderer_->AddActor(selectionAxes_);

  // Seen from the optical centre the camera's own axes collapse to a dot in the middle of the
  // picture: hidden whenever the eye is (nearly) there, checked just before each render.
  auto hideAxesAtEye = vtkSmartPointer<vtkCallbackCommand>::New();
  hideAxesAtEye->SetClientData(this);
  hideAxesAtEye->SetCallback([](vtkObject*, unsigned long, void* self, void*) {
    auto* scene = static_cast<CloudScene*>(self);
    double eye[3];
    scene->renderer_->GetActiveCamera()->GetPosition(eye);
    const bool atEye = Eigen::Vector3d(eye[0], eye[1], eye[2]).norm() < 0.02;
    scene->cameraAxes_->SetVisibility(scene->layers_[int(SceneLayer::Axes)] && !atEye);
  });
  axesObserver_ = renderer_->AddObserver(vtkCommand::StartEvent, hideAxesAtEye);

  picker_ = vtkSmartPointer<vtkCellPicker>::New();
  picker_->PickFromListOn();
  picker_->SetTolerance(0.0005);
  updateGuides();
  restyle();
}

CloudScene::~CloudScene() {
  // The render window keeps the renderer alive after the scene; its callback points here.
  renderer_->RemoveObserver(axesObserver_);
}

bool CloudScene::setBundle(std::shared_ptr<const ViewBundle> bundle) {
  // Keep the selection when the bundle is a refresh of the same view (labels edited, detector
  // rerun): indices still name the same instances there.
  const bool sameView = bundle && bundle_ && bundle->sceneIndex >= 0 &&
                        bundle->sceneIndex == bundle_->sceneIndex &&
                        bundle->viewIndex == bundle_->viewIndex;
  bundle_ = std::move(bundle);
  if (!sameView) setCandidate(nullptr);
  const View* view = bundle_ ? bundle_->view.get() : nullptr;
  cloud_.build(view, bundle_ ? bundle_->tablePlane : std::nullopt);
  cloud_.applyColorMode(colorMode_);
  cloudActor_->GetMapper()->SetInputDataObject(cloud_.polyData());

  clearItems();
  displayIndex_ = -1;  // the new items are at the bundle's poses
  if (view) {
    for (std::size_t i = 0; i < view->instances.size(); ++i)
      instances_.push_back(makeItem(i < bundle_->meshes.size() ? bundle_->meshes[i] : nullptr,
                                    view->instances[i].pose));
    for (const HypothesisOverlay& h : bundle_->hypotheses)
      hypotheses_.push_back(makeItem(h.mesh, h.pose));
  }
  // After the new items hold their geometry, so meshes shared with the last view survive.
  meshCache_.prune();
  if (!sameView || selectedInstance_ >= int(instances_.size())) selectedInstance_ = -1;
  if (!sameView || selectedHypothesis_ >= int(hypotheses_.size())) selectedHypothesis_ = -1;
  updateGuides();
  restyle();
  return sameView;
}

CloudScene::MeshItem CloudScene::makeItem(const std::shared_ptr<const Mesh>& mesh,
                                          const Eigen::Isometry3d& pose) {
  MeshItem item;
  auto matrix = toVtkMatrix(pose);
  vtkSmartPointer<vtkPolyData> outline;
  if (mesh && !mesh->empty()) {
    const MeshGeometry& g = meshCache_.get(mesh);
    // One mapper per actor: VTK keys its buffer rebuilds on the property of the actor drawn,
    // so actors sharing a mapper with different styles would rebuild on every frame. The
    // shared polydata still lets the render window's buffer cache share the GPU arrays.
    auto mapper = vtkSmartPointer<vtkPolyDataMapper>::New();
    mapper->SetInputData(g.surface);
    mapper->ScalarVisibilityOff();
    // Surfaces are drawn kMeshInflation outside the true ones, so points on a correct model
    // are behind them; a point is drawn as a square at one depth, though, and where the
    // surface is seen at a grazing angle part of the square would poke through: the slope
    // term (factor) pulls such surfaces forward by a couple of pixels' worth of depth.
    mapper->SetRelativeCoincidentTopologyPolygonOffsetParameters(-2, 0);
    item.actor = vtkSmartPointer<vtkActor>::New();
    item.actor->SetMapper(mapper);
    item.actor->SetUserMatrix(matrix);
    renderer_->AddActor(item.actor);
    outline = g.outline;
    item.centre = pose * g.centre;
    item.localCentre = g.centre;
    item.radius = g.radius;
  } else {
    // No mesh: a 4 cm box at the pose marks where the instance is.
    outline = boxOutline(Eigen::Vector3d::Constant(-0.02), Eigen::Vector3d::Constant(0.02));
    item.centre = pose.translation();
  }
  item.matrix = matrix;
  item.outline = lineActor(outline, Qt::white, 2);
  item.outline->SetUserMatrix(matrix);
  renderer_->AddActor(item.outline);
  return item;
}

void CloudScene::clearItems() {
  for (auto* items : {&instances_, &hypotheses_}) {
    for (const MeshItem& item : *items) {
      if (item.actor) renderer_->RemoveActor(item.actor);
      renderer_->RemoveActor(item.outline);
    }
    items->clear();
  }
}

void CloudScene::setColorMode(CloudColorMode mode) {
  colorMode_ = mode;
  cloud_.applyColorMode(mode);
}

void CloudScene::setPointSize(double pixels) {
  cloudActor_->GetProperty()->SetPointSize(float(pixels));
}

void CloudScene::setLayerVisible(SceneLayer layer, bool visible) {
  layers_[int(layer)] = visible;
  restyle();
}

void CloudScene::setSelectedInstance(int index) {
  selectedInstance_ = index >= 0 && index < int(instances_.size()) ? index : -1;
  restyle();
}

void CloudScene::setSelectedHypothesis(int index) {
  selectedHypothesis_ = index >= 0 && index < int(hypotheses_.size()) ? index : -1;
  restyle();
}

void CloudScene::updateGuides() {
  const View* view = bundle_ && bundle_->view ? bundle_->view.get() : nullptr;
  auto mapperOf = [](vtkActor* a) { return static_cast<vtkPolyDataMapper*>(a->GetMapper()); };
  mapperOf(frustum_)->SetInputData(view ? frustumGeometry(view->intrinsics, 0.3)
                                        : vtkSmartPointer<vtkPolyData>::New());
  if (view && bundle_->tablePlane && bundle_->tablePlane->head<3>().norm() > 0) {
    mapperOf(table_)->SetInputData(
        quadGeometry(tableQuad(*bundle_->tablePlane, cloud_.xyz(), cloud_.pointCount(), 0.004)));
  } else {
    mapperOf(table_)->SetInputData(vtkSmartPointer<vtkPolyData>::New());
  }
}

void CloudScene::restyle() {
  const View* view = bundle_ && bundle_->view ? bundle_->view.get() : nullptr;
  cloudActor_->SetVisibility(layers_[int(SceneLayer::Cloud)] && cloud_.pointCount() > 0);
  frustum_->SetVisibility(layers_[int(SceneLayer::Frustum)] && view);
  table_->SetVisibility(layers_[int(SceneLayer::TablePlane)] && view && bundle_->tablePlane);
  cameraAxes_->SetVisibility(layers_[int(SceneLayer::Axes)]);

  const bool gtOn = layers_[int(SceneLayer::GroundTruth)];
  for (int i = 0; i < int(instances_.size()); ++i) {
    const MeshItem& item = instances_[i];
    const GtInstance& gt = view->instances[i];
    const bool selected = i == selectedInstance_;
    const bool missed = i < int(bundle_->missed.size()) && bundle_->missed[i];
    const QColor base = objectColor(gt.objectId);
    if (item.actor) {
      vtkProperty* p = item.actor->GetProperty();
      // Each property is set once per pass with its final value: VTK rebuilds a mapper's
      // buffers whenever its actor's property is modified, and set-then-reset counts.
      const bool wire = gt.label == VisibilityLabel::FullyOccluded;
      p->SetRepresentation(wire ? VTK_WIREFRAME : VTK_SURFACE);
      // Solid surfaces are one layer per object: VTK's order-independent transparency weighs
      // all translucent layers alike, so unculled back faces would show through even a nearly
      // opaque front face, and differently where cloud points hide them, which draws the
      // sensor's scan lines across the surface. The wireframe keeps its whole cage.
      p->SetBackfaceCulling(!wire);
      p->SetLineWidth(selected ? 2.5f : 1.0f);
      // Brighter and nearly opaque when selected; the ambient term lifts its shadowed side
      // so it reads as highlighted from any direction.
      p->SetAmbient(selected ? 0.35 : 0.1);
      double opacity = selected ? 0.85 : 0.55;
      QColor color = selected ? base.lighter(150) : base;
      if (wire) {
        opacity = selected ? 1.0 : 0.8;
      } else if (gt.label == VisibilityLabel::Ignore) {
        color = selected ? desaturated(base).lighter(140) : desaturated(base);
        opacity = selected ? 0.5 : 0.18;
      }
      setColor(p, color);
      p->SetOpacity(opacity);
      item.actor->SetVisibility(gtOn);
    }
    setColor(item.outline->GetProperty(), selected ? QColor(Qt::white)
                                          : missed ? missedColor()
                                                   : base);
    item.outline->SetVisibility(gtOn && (selected || missed || !item.actor));
  }

  const bool hypOn = layers_[int(SceneLayer::Hypotheses)];
  for (int i = 0; i < int(hypotheses_.size()); ++i) {
    const MeshItem& item = hypotheses_[i];
    const HypothesisOverlay& h = bundle_->hypotheses[i];
    const bool selected = i == selectedHypothesis_;
    const bool dimmed = !h.declared || h.status == HypothesisStatus::NotDeclared;
    const QColor base = statusColor(h.status);
    if (item.actor) {
      // Wireframe, so a hypothesis stays readable where it coincides with a solid
      // ground-truth mesh.
      vtkProperty* p = item.actor->GetProperty();
      p->SetRepresentationToWireframe();
      p->LightingOff();
      setColor(p, selected ? base.lighter(140) : base);
      p->SetLineWidth(selected ? 2.5f : 1.0f);
      p->SetOpacity(selected ? 1.0 : dimmed ? 0.2 : 0.75);
      item.actor->SetVisibility(hypOn);
    }
    setColor(item.outline->GetProperty(), selected ? QColor(Qt::white) : base);
    item.outline->SetVisibility(hypOn && (selected || !item.actor));
  }

  // The selected instance's model axes, sized to the object.
  const bool axesOn = layers_[int(SceneLayer::Axes)] && selectedInstance_ >= 0;
  selectionAxes_->SetVisibility(axesOn);
  if (axesOn) {
    selectionAxes_->SetScale(1.2 * instances_[selectedInstance_].radius);
    selectionAxes_->SetUserMatrix(toVtkMatrix(shownPose(selectedInstance_)));
  }
}

Eigen::Vector3d CloudScene::instanceLocalCentre(int index) const {
  if (index < 0 || index >= int(instances_.size())) return Eigen::Vector3d::Zero();
  return instances_[index].localCentre;
}

Eigen::Isometry3d CloudScene::shownPose(int index) const {
  return index == displayIndex_ ? displayPose_ : bundle_->view->instances[index].pose;
}

void CloudScene::writePose(MeshItem& item, const Eigen::Isometry3d& pose) {
  // In place: the actor and its outline share the matrix, and no new VTK object per mouse move.
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c)
      item.matrix->SetElement(r, c, pose.matrix()(r, c));
  item.matrix->Modified();
  item.centre = pose * item.localCentre;
}

void CloudScene::setDisplayPose(int index, const Eigen::Isometry3d& pose) {
  if (index < 0 || index >= int(instances_.size())) return;
  if (displayIndex_ != index) clearDisplayPose();
  displayIndex_ = index;
  displayPose_ = pose;
  writePose(instances_[index], pose);
  if (index == selectedInstance_) selectionAxes_->SetUserMatrix(toVtkMatrix(pose));
}

void CloudScene::clearDisplayPose() {
  if (displayIndex_ < 0 || displayIndex_ >= int(instances_.size())) {
    displayIndex_ = -1;
    return;
  }
  const int index = displayIndex_;
  displayIndex_ = -1;
  const Eigen::Isometry3d& pose = bundle_->view->instances[index].pose;
  writePose(instances_[index], pose);
  if (index == selectedInstance_) selectionAxes_->SetUserMatrix(toVtkMatrix(pose));
}

}  // namespace gts::ui
