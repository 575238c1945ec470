#pragma once
// The Properties dock: the selected instance's facts (object, model, label, the automatic
// fraction and its sensitivity to delta, why it needs review) and its pose as numbers that can
// be edited: translation in mm and rotation as XYZ Euler angles in degrees. Editing a number and
// pressing Enter (or leaving the field) emits poseEntered with the new model -> camera pose. The
// Snap and Place buttons ask the window to run ICP or the point-pair placement on the instance.
#include <Eigen/Geometry>
#include <QWidget>
#include <array>
#include <memory>

#include "gts/ui/view_bundle.h"

class QDoubleSpinBox;
class QLabel;
class QPlainTextEdit;
class QPushButton;

namespace gts {
class Dataset;
namespace ui {

class PropertiesPanel : public QWidget {
  Q_OBJECT
 public:
  explicit PropertiesPanel(QWidget* parent = nullptr);
  // Shows instance `index` of the bundle's view; -1 (or no bundle) shows nothing selected.
  void showInstance(std::shared_ptr<const ViewBundle> bundle, const Dataset* dataset, int index);
  // Shows a pose that is being edited live (a gizmo drag) without a new bundle.
  void showPose(const Eigen::Isometry3d& pose);
  // The outcome of the last snap or placement, shown under the buttons.
  void setAlignmentText(const QString& text);
  QString alignmentText() const;
  QString poseText() const;
  QString sensitivityText() const;

  // The shown pose with field `field` (0-5) as typed: a translation field replaces that
  // coordinate, a rotation field replaces the rotation by the three angles.
  Eigen::Isometry3d enteredPose(int field) const;
  // The field of translation (0-2: x, y, z mm) or rotation (3-5: about x, y, z, degrees).
  QDoubleSpinBox* poseField(int i) const { return fields_[i]; }
  QPushButton* snapButton() const { return snap_; }
  QPushButton* placeButton() const { return place_; }

 Q_SIGNALS:
  void poseEntered(const Eigen::Isometry3d& pose);
  void snapRequested();
  void placeRequested();

 private:
  void setFieldsEnabled(bool on);

  QLabel* object_;
  QLabel* mesh_;
  QLabel* label_;
  QLabel* automatic_;
  QLabel* sensitivity_;
  QLabel* review_;
  std::array<QDoubleSpinBox*, 6> fields_{};
  QPushButton* snap_;
  QPushButton* place_;
  QLabel* alignment_;
  QPlainTextEdit* matrix_;
  Eigen::Isometry3d shown_ = Eigen::Isometry3d::Identity();
  std::array<double, 6> shownValues_{};  // the fields' values for shown_
  bool updating_ = false;                // fields being filled in: their changes are not the user's
};

}  // namespace ui
}  // namespace gts
