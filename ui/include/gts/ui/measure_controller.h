#pragma once
// View -> Measure distance (M, while a view has the focus): two clicks on observed points - in
// the 2D image (its depth) or on the 3D view's cloud - give the straight-line distance between
// them in millimetres, shown in the status line and as two markers in the image. A third click
// starts a new measurement; M again ends the mode, and going to another view clears the points
// (they belong to the view they were picked in).
#include <QObject>
#include <optional>
#include <vector>

#include <Eigen/Core>

class QAction;
class QMenu;

namespace gts::ui {

class CloudView;
class ImageView;
class WindowContext;

class MeasureController : public QObject {
  Q_OBJECT
 public:
  MeasureController(WindowContext& context, CloudView* cloud, ImageView* image, QObject* parent);
  void addActions(QMenu* view);
  bool isMeasuring() const { return active_; }
  void setMeasuring(bool on);
  // A point picked while measuring (camera frame, metres); the image's click and the 3D view's
  // pick call it. Returns whether it was taken.
  bool pick(const Eigen::Vector3d& point);
  bool pickPixel(int u, int v);  // the observed point at an image pixel; false where no depth
  void viewChanged();            // the points were of the view before
  // The last distance measured (metres), if any.
  std::optional<double> distance() const { return distance_; }

 Q_SIGNALS:
  void measured(double metres);
  void measuringChanged(bool on);

 private:
  void showMarkers();

  WindowContext& context_;
  CloudView* cloud_;
  ImageView* image_;
  QAction* action_ = nullptr;
  bool active_ = false;
  std::vector<Eigen::Vector3d> points_;  // 0, 1 or 2 of them
  std::optional<double> distance_;
};

}  // namespace gts::ui
