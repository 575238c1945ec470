#include "gts/ui/cloud_view.h"

#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkUnsignedCharArray.h>

#include <cmath>

#include "gts/dataset/types.h"

namespace gts::ui {

CloudView::CloudView(QWidget* parent) : QVTKOpenGLNativeWidget(parent) {
  auto window = vtkSmartPointer<vtkGenericOpenGLRenderWindow>::New();
  setRenderWindow(window);
  renderer_ = vtkSmartPointer<vtkRenderer>::New();
  renderer_->SetBackground(0.12, 0.13, 0.15);
  renderer_->SetBackground2(0.24, 0.26, 0.30);
  renderer_->GradientBackgroundOn();
  window->AddRenderer(renderer_);
  setMinimumSize(320, 240);
}

void CloudView::setView(const View* view) {
  if (cloudActor_) renderer_->RemoveActor(cloudActor_);
  cloudActor_ = nullptr;
  pointCount_ = 0;
  if (view && !view->cloud.empty()) {
    auto points = vtkSmartPointer<vtkPoints>::New();
    auto colors = vtkSmartPointer<vtkUnsignedCharArray>::New();
    colors->SetNumberOfComponents(3);
    colors->SetName("rgb");
    const int n = view->cloud.rows * view->cloud.cols;
    points->Allocate(n);
    colors->Allocate(3 * n);
    const bool haveColor = view->color.size() == view->cloud.size();
    for (int r = 0; r < view->cloud.rows; ++r) {
      const auto* p = view->cloud.ptr<cv::Vec3f>(r);
      const auto* c = haveColor ? view->color.ptr<cv::Vec3b>(r) : nullptr;
      for (int x = 0; x < view->cloud.cols; ++x) {
        if (!std::isfinite(p[x][2]) || p[x][2] <= 0) continue;
        points->InsertNextPoint(p[x][0], p[x][1], p[x][2]);
        const unsigned char rgb[3] = {c ? c[x][2] : (unsigned char)200,
                                      c ? c[x][1] : (unsigned char)200,
                                      c ? c[x][0] : (unsigned char)200};
        colors->InsertNextTypedTuple(rgb);
      }
    }
    pointCount_ = static_cast<int>(points->GetNumberOfPoints());
    auto verts = vtkSmartPointer<vtkCellArray>::New();
    verts->AllocateEstimate(pointCount_, 1);
    for (vtkIdType i = 0; i < pointCount_; ++i) verts->InsertNextCell(1, &i);
    auto poly = vtkSmartPointer<vtkPolyData>::New();
    poly->SetPoints(points);
    poly->SetVerts(verts);
    poly->GetPointData()->SetScalars(colors);
    auto mapper = vtkSmartPointer<vtkPolyDataMapper>::New();
    mapper->SetInputData(poly);
    cloudActor_ = vtkSmartPointer<vtkActor>::New();
    cloudActor_->SetMapper(mapper);
    cloudActor_->GetProperty()->SetPointSize(2);
    renderer_->AddActor(cloudActor_);
  }
  // Look through the sensor: camera at the origin, +z forward, y down in the image.
  vtkCamera* cam = renderer_->GetActiveCamera();
  cam->SetPosition(0, 0, 0);
  cam->SetFocalPoint(0, 0, 1);
  cam->SetViewUp(0, -1, 0);
  if (view) {
    const double fovY = 2.0 * std::atan(0.5 * view->intrinsics.height / view->intrinsics.fy);
    cam->SetViewAngle(fovY * 180.0 / M_PI);
  }
  renderer_->ResetCameraClippingRange();
  renderWindow()->Render();
  update();
}

}  // namespace gts::ui
