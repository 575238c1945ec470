#pragma once
// The annotation document: the corrected ground truth over a read-only dataset. The dataset is
// never written; the document holds only the differences (label, pose and removal overrides of
// source instances, instances the user added, rejected hypotheses) and the change log, and
// computes the effective instances of a view from the source's on demand.
//
// Edits go through commands (commands.h) run by a History (history.h), which gives undo, redo
// and the change log; the raw setters at the end of the class exist for those commands.
//
// Multi-view scenes: when the views of a scene have camera poses (ViewInfo::cameraToScene), an
// instance is one object in the scene frame seen from every view. The rule that identifies it
// across views is "same objectId and same instanceIndex": TUW and the generator number K per
// object per scene, and BOP lists a scene's objects in the same order in every image. Where a
// view has no camera pose, or no instance with that identity, an edit stays in its own view.
//
// Not thread-safe: use it from one thread (the GUI's), and hand other threads copies of
// instances() results.
#include <Eigen/Geometry>
#include <cstddef>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <utility>
#include <vector>

#include "gts/annotate/corrections.h"
#include "gts/annotate/keys.h"
#include "gts/dataset/dataset.h"

namespace gts {

struct Project;

class AnnotationDocument {
 public:
  explicit AnnotationDocument(std::shared_ptr<const Dataset> dataset, Corrections corrections = {});
  // The document of a project read with readProject(); `dataset` is the project's dataset.
  // Corrections that refer to views or instances the dataset no longer has are kept (and saved
  // again) but show nowhere.
  static AnnotationDocument fromProject(std::shared_ptr<const Dataset> dataset,
                                        const Project& project);
  // Puts the corrections and the change log into `project`, ready for writeProject().
  void storeIn(Project& project) const;

  const Dataset& dataset() const { return *dataset_; }
  const std::shared_ptr<const Dataset>& datasetPtr() const { return dataset_; }

  // --- The effective ground truth -------------------------------------------------------------
  // The view's instances with every correction applied: source instances in source order
  // (without the removed ones), then the added ones in key order. Throws gts::Error when the
  // indices are out of range or the source annotation is unreadable.
  std::vector<GtInstance> instances(std::size_t sceneIndex, std::size_t viewIndex) const;
  // The keys of instances(sceneIndex, viewIndex), in the same order.
  std::vector<InstanceKey> keys(std::size_t sceneIndex, std::size_t viewIndex) const;
  // One effective instance; nullopt when there is no such instance or it was removed.
  std::optional<GtInstance> instance(const InstanceKey& key) const;
  bool contains(const InstanceKey& key) const { return instance(key).has_value(); }

  bool isEdited(const InstanceKey& key) const;  // any correction, including removal
  bool isAdded(const InstanceKey& key) const;   // not in the source (user or promoted)
  bool isRemoved(const InstanceKey& key) const;
  // The corrections of one view's instances, removed ones included.
  std::map<InstanceKey, InstanceEdit> editsOf(std::size_t sceneIndex, std::size_t viewIndex) const;

  bool isRejected(const HypothesisKey& key) const { return corrections_.rejected.count(key) > 0; }
  // Whether an instance promoted from this hypothesis exists (and is not removed).
  bool isPromoted(const HypothesisKey& key) const;
  const std::set<HypothesisKey>& rejectedHypotheses() const { return corrections_.rejected; }

  // --- Views and scenes ------------------------------------------------------------------------
  // (sceneIndex, viewIndex) of the view with these ids; nullopt when the dataset has none.
  std::optional<std::pair<std::size_t, std::size_t>> indexOf(int sceneId, int viewId) const;
  std::optional<Eigen::Isometry3d> cameraToScene(int sceneId, int viewId) const;
  // The instance index an instance of `objectId` added to the view gets: one more than the
  // largest the view has (source or added, removed ones included, so a key is never reused).
  int nextInstanceIndex(int sceneId, int viewId, int objectId) const;
  // Where `pose` (model -> camera of key's view) puts the same scene instance in the other views
  // of the scene: T_cam_B = cameraToScene(B)^-1 * cameraToScene(A) * pose for every other view B
  // with a camera pose and an effective instance of the same objectId and instanceIndex. Empty
  // when key's own view has no camera pose.
  std::vector<std::pair<InstanceKey, Eigen::Isometry3d>> sameInstanceInOtherViews(
      const InstanceKey& key, const Eigen::Isometry3d& pose) const;

  // --- State, as stored in the project ---------------------------------------------------------
  const Corrections& corrections() const { return corrections_; }
  const ChangeLog& changeLog() const { return corrections_.log; }
  ChangeLog& changeLog() { return corrections_.log; }

  // --- Raw access for commands: no checks, no log ----------------------------------------------
  std::optional<InstanceEdit> edit(const InstanceKey& key) const;
  // Replaces the key's correction; nullopt erases it (the instance is the source's again, or for
  // an added instance, gone).
  void setEdit(const InstanceKey& key, std::optional<InstanceEdit> edit);
  void setRejected(const HypothesisKey& key, bool rejected);
  // The instance as the source dataset has it; nullopt for added instances and unknown keys.
  std::optional<GtInstance> sourceInstance(const InstanceKey& key) const;

 private:
  const std::vector<GtInstance>& source(std::size_t sceneIndex, std::size_t viewIndex) const;
  // The instance of `base` with the correction `e` applied.
  static GtInstance effective(GtInstance base, const InstanceEdit& e);

  std::shared_ptr<const Dataset> dataset_;
  Corrections corrections_;
  std::map<std::pair<int, int>, std::pair<std::size_t, std::size_t>> indexOfIds_;
  // Dataset::instances reads files (BOP: a whole scene's scene_gt.json) on every call, and the
  // source never changes, so each view's source instances are read once.
  mutable std::map<std::pair<std::size_t, std::size_t>, std::vector<GtInstance>> sourceCache_;
};

}  // namespace gts
