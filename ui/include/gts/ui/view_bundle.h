#pragma once
// Everything the views show for one dataset view, prepared off the GUI thread and then shared
// read-only: the loaded view, the meshes of its instances, the rendered visibility (silhouettes,
// visible/occluded pixel classes, rendered depth for the residual overlay) and the hypotheses
// with their match status against the current labels.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "gts/dataset/mesh.h"
#include "gts/dataset/types.h"
#include "gts/eval/matching.h"  // HypothesisStatus: how a hypothesis compares with the labels
#include "gts/visibility/visibility.h"

namespace gts::detect {
struct ViewDetections;
}

namespace gts::ui {

struct HypothesisOverlay {
  int setIndex = 0;  // index into the view's hypotheses in the loaded set
  int cluster = -1;  // the detector's cluster it is the best candidate of (-1: imported)
  int objectId = 0;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  // model -> camera
  double score = 0;
  bool declared = true;  // false: below the score threshold, drawn dimmed
  HypothesisStatus status = HypothesisStatus::FalsePositive;  // against the current labels
  double translationError = 0;       // metres, to the matched or nearest instance (inf: none)
  int matchedInstance = -1;          // index into view->instances when a true positive
  std::shared_ptr<const Mesh> mesh;  // null when the object has no mesh
};

// One candidate of the detector's explanation, selected in the Hypotheses dock: its posed model
// and its RANSAC inliers (test feature <-> model point), drawn in both views.
struct CandidateOverlay {
  int objectId = 0;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  // model -> camera
  std::shared_ptr<const Mesh> mesh;                        // null when the object has none
  std::vector<Eigen::Vector2i> pixels;                     // the test features' pixels
  std::vector<Eigen::Vector3d> testPoints;                 // their points, camera frame
  std::vector<Eigen::Vector3d> modelPoints;  // the matched model points at the RANSAC pose
};

struct ViewBundle {
  int sceneIndex = -1, viewIndex = -1;
  std::shared_ptr<const View> view;
  // Per ground-truth instance (same order as view->instances); null where there is no mesh.
  std::vector<std::shared_ptr<const Mesh>> meshes;
  // Rendered visibility of the instances that have meshes; null when none has one.
  std::shared_ptr<const ViewVisibility> visibility;
  std::vector<HypothesisOverlay> hypotheses;
  // Per hypothesis: CV_8U 255 where it renders alone (empty when it has no mesh).
  std::vector<cv::Mat> hypothesisMasks;
  std::vector<bool> missed;  // per instance: counted but matched by no declared hypothesis
  std::vector<bool> edited;  // per instance: changed by the user in this project
  // Per instance, from the rendered visibility (occluder-aware rule, default label policy): the
  // label the policy gives, whether it needs review and why. Unknown / false without a mesh.
  std::vector<VisibilityLabel> autoLabel;
  std::vector<double> autoFraction;
  std::vector<bool> needsReview;
  std::vector<std::string> reviewReason;
  // Per instance: a label set by hand that the computed visible fraction contradicts (two
  // answers for one object; also counted in needsReview).
  std::vector<bool> contradicted;
  // The supporting plane in the camera frame (n.x + d = 0, n towards the camera), when known:
  // the one the detector found (tablePlaneDetected), else the scene frame's.
  std::optional<Eigen::Vector4d> tablePlane;
  bool tablePlaneDetected = false;
  // The built-in detector's explanation of the view (clusters, candidates, decisions); null for
  // imported results or a view it did not run on.
  std::shared_ptr<const detect::ViewDetections> detections;
  // The global verification's solution rendered as it scored it - its kept hypotheses in front
  // of the table - in metres (CV_32F, 0 where nothing); empty when the view was not verified.
  cv::Mat solutionDepth;
};

}  // namespace gts::ui
