#pragma once
// Internal to CloudView: the VTK scene of one ViewBundle, independent of Qt. It owns the
// renderer and every actor; selection, styles and layer toggles only change actor properties,
// so the cloud (the one big buffer) is uploaded once per view.
#include <vtkSmartPointer.h>
#include <Eigen/Geometry>
#include <array>
#include <memory>
#include <vector>

#include "gts/ui/cloud_view_cloud.h"
#include "gts/ui/cloud_view_meshes.h"
#include "gts/ui/cloud_view_types.h"

class vtkActor;
class vtkCellPicker;
class vtkMatrix4x4;
class vtkRenderer;

namespace gts::ui {

struct CandidateOverlay;
struct ViewBundle;

class CloudScene {
 public:
  CloudScene();
  ~CloudScene();
  CloudScene(const CloudScene&) = delete;
  CloudScene& operator=(const CloudScene&) = delete;

  vtkRenderer* renderer() const { return renderer_; }
  // True when the bundle is a refresh of the view shown (same scene and view index, both
  // known): the selection is kept then, else cleared.
  bool setBundle(std::shared_ptr<const ViewBundle> bundle);
  const std::shared_ptr<const ViewBundle>& bundle() const { return bundle_; }
  int pointCount() const { return cloud_.pointCount(); }
  double medianDepth() const { return cloud_.medianDepth(); }
  int cachedMeshCount() const { return meshCache_.size(); }

  void setColorMode(CloudColorMode mode);
  CloudColorMode colorMode() const { return colorMode_; }
  void setPointSize(double pixels);
  void setLayerVisible(SceneLayer layer, bool visible);
  bool layerVisible(SceneLayer layer) const { return layers_[int(layer)]; }
  // -1 clears; out-of-range indices clear too.
  void setSelectedInstance(int index);
  int selectedInstance() const { return selectedInstance_; }
  void setSelectedHypothesis(int index);
  int selectedHypothesis() const { return selectedHypothesis_; }

  // Camera-frame bounding sphere of an instance: its posed mesh's box, or a small sphere at
  // the pose origin when it has no mesh. False for an invalid index.
  bool instanceSphere(int index, Eigen::Vector3d* centre, double* radius) const;
  // Model-frame centre of an instance's mesh bounding box (the origin without a mesh or for
  // an invalid index).
  Eigen::Vector3d instanceLocalCentre(int index) const;
  // Draws one instance at `pose` instead of its bundle pose (mesh, outline, selection axes,
  // picking, bounds) until clearDisplayPose() or the next setBundle(): the pose gizmo moves the
  // mesh while the caller's new bundle is still being built. Matrix writes only.
  void setDisplayPose(int index, const Eigen::Isometry3d& pose);
  void clearDisplayPose();

  // The detector's candidate selected in the Hypotheses dock (null: none; a new view clears
  // it): its mesh at its pose in magenta, and a line from each RANSAC inlier's test point to
  // the model point it matched (cloud_view_candidate.cpp).
  void setCandidate(std::shared_ptr<const CandidateOverlay> candidate);
  bool hasCandidate() const { return candidateOverlay_ != nullptr; }
  int candidateLineCount() const;

  // What is under display position (x, y) (VTK display pixels, origin bottom-left): the
  // nearest visible instance or hypothesis mesh, else the nearest visible cloud point within
  // `tolerancePixels`.
  CloudPick pick(double x, double y, double tolerancePixels) const;

 private:
  struct MeshItem {
    vtkSmartPointer<vtkActor> actor;       // null when there is no mesh
    vtkSmartPointer<vtkActor> outline;     // bounding box, shown when selected or missed
    vtkSmartPointer<vtkMatrix4x4> matrix;  // the pose, shared by actor and outline
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();       // camera frame
    Eigen::Vector3d localCentre = Eigen::Vector3d::Zero();  // model frame
    double radius = 0.03;
  };
  MeshItem makeItem(const std::shared_ptr<const Mesh>& mesh, const Eigen::Isometry3d& pose);
  void clearItems();
  // Re-applies colours, representation, opacity and visibility of every mesh actor from the
  // labels, statuses, selection and layers. Property changes only: no geometry is touched.
  void restyle();
  void updateGuides();
  // The pose an instance is drawn at: its display pose when overridden, else the bundle's.
  Eigen::Isometry3d shownPose(int index) const;
  void writePose(MeshItem& item, const Eigen::Isometry3d& pose);

  vtkSmartPointer<vtkRenderer> renderer_;
  std::shared_ptr<const ViewBundle> bundle_;
  CloudGeometry cloud_;
  vtkSmartPointer<vtkActor> cloudActor_;
  MeshCache meshCache_;
  std::vector<MeshItem> instances_, hypotheses_;
  vtkSmartPointer<vtkActor> frustum_, table_;
  std::shared_ptr<const CandidateOverlay> candidateOverlay_;
  vtkSmartPointer<vtkActor> candidate_, candidateLines_;  // null while none is shown
  vtkSmartPointer<vtkActor> cameraAxes_, selectionAxes_;
  vtkSmartPointer<vtkCellPicker> picker_;
  unsigned long axesObserver_ = 0;
  std::array<bool, kSceneLayerCount> layers_;
  CloudColorMode colorMode_ = CloudColorMode::Rgb;
  int selectedInstance_ = -1, selectedHypothesis_ = -1;
  int displayIndex_ = -1;  // the instance drawn at displayPose_, -1: none
  Eigen::Isometry3d displayPose_ = Eigen::Isometry3d::Identity();
};

}  // namespace gts::ui
