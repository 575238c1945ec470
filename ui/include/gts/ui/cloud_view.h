#pragma once
// The 3D view: a view's organized cloud as coloured points in a QVTKOpenGLNativeWidget.
#include <QVTKOpenGLNativeWidget.h>
#include <vtkSmartPointer.h>

class vtkRenderer;
class vtkActor;

namespace gts {
struct View;
namespace ui {

class CloudView : public QVTKOpenGLNativeWidget {
  Q_OBJECT
 public:
  explicit CloudView(QWidget* parent = nullptr);
  // Replaces the displayed cloud (nullptr clears it) and resets the camera to the sensor's.
  void setView(const View* view);
  int pointCount() const { return pointCount_; }

 private:
  vtkSmartPointer<vtkRenderer> renderer_;
  vtkSmartPointer<vtkActor> cloudActor_;
  int pointCount_ = 0;
};

}  // namespace ui
}  // namespace gts
