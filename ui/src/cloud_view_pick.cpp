// CloudScene's queries: picking at a display position and instance bounds.
#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkCellPicker.h>
#include <vtkRenderer.h>

#include <algorithm>
#include <cmath>

#include "gts/ui/cloud_view_scene.h"

namespace gts::ui {
namespace {

Eigen::Vector3d displayToWorld(vtkRenderer* renderer, double x, double y, double z) {
  renderer->SetDisplayPoint(x, y, z);
  renderer->DisplayToWorld();
  const double* w = renderer->GetWorldPoint();
  return Eigen::Vector3d(w[0], w[1], w[2]) / (w[3] != 0 ? w[3] : 1.0);
}

}  // namespace

bool CloudScene::instanceSphere(int index, Eigen::Vector3d* centre, double* radius) const {
  if (index < 0 || index >= int(instances_.size())) return false;
  *centre = instances_[index].centre;
  *radius = instances_[index].radius;
  return true;
}

CloudPick CloudScene::pick(double x, double y, double tolerancePixels) const {
  CloudPick result;
  // Meshes first: an instance is what a click on its surface means even where its own cloud
  // points lie on that surface too. Ground truth and hypotheses are picked separately because
  // a true positive coincides with its instance: the hypothesis wins only when it is clearly
  // (1 cm) in front, otherwise clicking an object selects the object.
  Eigen::Vector3d eye;
  renderer_->GetActiveCamera()->GetPosition(eye.data());
  const auto pickMeshes = [&](const std::vector<MeshItem>& items, CloudPick::Kind kind) {
    CloudPick hit;
    picker_->InitializePickList();
    int candidates = 0;
    for (const MeshItem& item : items)
      if (item.actor && item.actor->GetVisibility()) {
        picker_->AddPickList(item.actor);
        ++candidates;
      }
    if (candidates == 0 || !picker_->Pick(x, y, 0, renderer_)) return hit;
    for (int i = 0; i < int(items.size()); ++i)
      if (items[i].actor.Get() == picker_->GetActor()) {
        const double* p = picker_->GetPickPosition();
        hit.kind = kind;
        hit.index = i;
        hit.point = Eigen::Vector3d(p[0], p[1], p[2]);
      }
    return hit;
  };
  const CloudPick gt = pickMeshes(instances_, CloudPick::Kind::Instance);
  const CloudPick hyp = pickMeshes(hypotheses_, CloudPick::Kind::Hypothesis);
  if (hyp.kind != CloudPick::Kind::None &&
      (gt.kind == CloudPick::Kind::None ||
       (hyp.point - eye).norm() + 0.01 < (gt.point - eye).norm()))
    return hyp;
  if (gt.kind != CloudPick::Kind::None) return gt;

  if (!cloudActor_->GetVisibility() || cloud_.pointCount() == 0) return result;
  vtkCamera* camera = renderer_->GetActiveCamera();
  const int* size = renderer_->GetSize();
  if (size[1] <= 0) return result;
  const Eigen::Vector3d dir = (displayToWorld(renderer_, x, y, 1.0) - eye).normalized();
  // The view angle spans the viewport's height (or width, with a horizontal view angle), so a
  // pixel subtends tan(angle / 2) / (span / 2).
  const double halfAngle = 0.5 * camera->GetViewAngle() * M_PI / 180.0;
  const int span = camera->GetUseHorizontalViewAngle() ? size[0] : size[1];
  const double tanTol = tolerancePixels * std::tan(halfAngle) / (0.5 * std::max(1, span));
  if (auto p = cloud_.pickAlongRay(eye, dir, tanTol)) {
    result.kind = CloudPick::Kind::Point;
    result.point = *p;
  }
  return result;
}

}  // namespace gts::ui
