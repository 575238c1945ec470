// The detector's selected candidate in the 3D view: its posed mesh and its inlier lines.
#include <vtkActor.h>
#include <vtkCellArray.h>
#include <vtkMatrix4x4.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>

#include "gts/ui/cloud_view_scene.h"
#include "gts/ui/view_bundle.h"

namespace gts::ui {

namespace {
// Candidates are magenta: no object colour, match status or guide uses it.
constexpr double kCandidateColor[3] = {1.0, 0.2, 0.85};
}  // namespace

int CloudScene::candidateLineCount() const {
  return candidateOverlay_ ? int(candidateOverlay_->testPoints.size()) : 0;
}

void CloudScene::setCandidate(std::shared_ptr<const CandidateOverlay> candidate) {
  for (vtkActor* a : {candidate_.Get(), candidateLines_.Get()})
    if (a) renderer_->RemoveActor(a);
  candidate_ = candidateLines_ = nullptr;
  candidateOverlay_ = std::move(candidate);
  if (!candidateOverlay_) return;
  const CandidateOverlay& c = *candidateOverlay_;
  if (c.mesh && !c.mesh->empty()) {
    auto mapper = vtkSmartPointer<vtkPolyDataMapper>::New();
    mapper->SetInputData(meshCache_.get(c.mesh).surface);
    mapper->ScalarVisibilityOff();
    candidate_ = vtkSmartPointer<vtkActor>::New();
    candidate_->SetMapper(mapper);
    candidate_->SetUserMatrix(toVtkMatrix(c.pose));
    vtkProperty* p = candidate_->GetProperty();
    p->SetRepresentationToWireframe();
    p->LightingOff();
    p->SetColor(kCandidateColor[0], kCandidateColor[1], kCandidateColor[2]);
    p->SetOpacity(0.8);
    candidate_->PickableOff();
    renderer_->AddActor(candidate_);
  }
  // Each inlier: its test point (a vertex) joined to the model point it matched.
  auto points = vtkSmartPointer<vtkPoints>::New();
  auto lines = vtkSmartPointer<vtkCellArray>::New();
  auto verts = vtkSmartPointer<vtkCellArray>::New();
  for (std::size_t i = 0; i < c.testPoints.size() && i < c.modelPoints.size(); ++i) {
    const vtkIdType a = points->InsertNextPoint(c.testPoints[i].data());
    const vtkIdType b = points->InsertNextPoint(c.modelPoints[i].data());
    const vtkIdType line[2] = {a, b};
    lines->InsertNextCell(2, line);
    verts->InsertNextCell(1, &a);
  }
  auto geometry = vtkSmartPointer<vtkPolyData>::New();
  geometry->SetPoints(points);
  geometry->SetLines(lines);
  geometry->SetVerts(verts);
  auto mapper = vtkSmartPointer<vtkPolyDataMapper>::New();
  mapper->SetInputData(geometry);
  mapper->ScalarVisibilityOff();
  candidateLines_ = vtkSmartPointer<vtkActor>::New();
  candidateLines_->SetMapper(mapper);
  vtkProperty* p = candidateLines_->GetProperty();
  p->LightingOff();
  p->SetColor(1.0, 0.95, 0.3);
  p->SetLineWidth(2.0f);
  p->SetPointSize(6.0f);
  candidateLines_->PickableOff();
  renderer_->AddActor(candidateLines_);
}

}  // namespace gts::ui
