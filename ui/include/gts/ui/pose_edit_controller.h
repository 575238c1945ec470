#pragma once
// The Pose menu: correcting the selected instance's pose by keyboard nudges (arrows, T/G,
// W/X, A/D, J/K; Shift x10, Ctrl x0.1), by numbers typed into the Properties dock, and by
// dragging the 3D view's handles (a live preview while dragging, one edit on release). Every
// change is one undoable SetPoseCommand, applied where the views have camera poses to the same
// object in every view of the scene; a run of nudges of one instance is one undo step.
#include <QElapsedTimer>
#include <QObject>
#include <optional>
#include <tuple>

#include <Eigen/Geometry>

#include "gts/annotate/keys.h"

class QMenu;

namespace gts {
class Command;
namespace ui {

class AlignController;
class CloudView;
class ImageView;
class NavigationController;
class PropertiesPanel;
class WindowContext;

class PoseEditController : public QObject {
  Q_OBJECT
 public:
  PoseEditController(WindowContext& context, const NavigationController& navigation,
                     CloudView* cloud, ImageView* image, PropertiesPanel* properties,
                     QObject* parent);
  // The nudges, the handles toggle (E), and the alignment's entries.
  void addActions(QMenu* pose, AlignController& align);

  // Sets the selected instance's pose as one undoable edit; false when nothing changed.
  bool setSelectedPose(const Eigen::Isometry3d& pose, const QString& why);
  // Moves it by `translation` (metres) and turns it by `rotation` (axis * angle, radians) about
  // its centre, both in the camera frame.
  void nudgeSelected(const Eigen::Vector3d& translation, const Eigen::Vector3d& rotation);
  // Nudges of one instance within this many ms of each other are one undo step (2000 ms).
  void setNudgeRunInterval(int ms) { nudgeRunMs_ = ms; }
  // Shows the 2D view, visibility and Properties at `pose` without an edit (coalesced to the
  // newest pose: a drag moves faster than a preview is built).
  void previewPose(const Eigen::Isometry3d& pose);
  void dropPreview() { previewPose_.reset(); }  // the view or selection changed
  int livePreviewCount() const { return previewCount_; }
  double livePreviewSeconds() const { return previewSeconds_; }
  // Shows the handles on the selected instance, or hides them.
  void updateGizmo();

 private:
  bool applySelectedPose(const Eigen::Isometry3d& pose, const QString& why, bool mergeWithLast);
  Eigen::Vector3d selectedCentre() const;  // the selected instance's posed model centre

  WindowContext& context_;
  const NavigationController& navigation_;
  CloudView* cloud_;
  ImageView* image_;
  PropertiesPanel* properties_;
  bool gizmoEnabled_ = true;
  std::optional<Eigen::Isometry3d> previewPose_;  // the newest dragged pose not yet previewed
  bool previewScheduled_ = false;
  std::tuple<int, int, int> previewFor_{-1, -1, -1};  // scene, view, instance of previewPose_
  int previewCount_ = 0;
  double previewSeconds_ = 0;
  // The last pose edit, and the last nudge with its instance and time (a run of nudges merges).
  const Command* lastPoseCommand_ = nullptr;
  const Command* lastNudge_ = nullptr;
  std::optional<InstanceKey> lastNudgeKey_;
  QElapsedTimer lastNudgeTime_;
  int nudgeRunMs_ = 2000;
};

}  // namespace ui
}  // namespace gts
