#pragma once
// Pose by RANSAC over feature correspondences (Algorithm 1 of the paper): one approximate
// nearest-neighbour index over the SIFT models of all objects (OpenCV FLANN, randomized
// kd-trees), so a query costs little more with 35 objects than with 10; per object, the test
// features whose nearest model features belong to it give the correspondences; RANSAC draws
// three, fits the rigid motion (Eigen's Umeyama), and scores it by the test features whose
// correspondent lands within eps3d of them; the best pose is refitted on its inliers.
#include <Eigen/Geometry>
#include <array>
#include <limits>
#include <memory>
#include <vector>

#include "gts/common/progress.h"
#include "gts/dataset/camera.h"
#include "gts/detect/features.h"
#include "gts/detect/models.h"

namespace gts::detect {

struct PoseParams {
  // Nearest model features looked up per test feature among all objects' (the paper looks up
  // each object's nearest; one shared index is what keeps 35 objects near the cost of 10). 24
  // found more objects than 8 on the default dataset; 48 no more than 24.
  int neighbours = 24;
  int checks = 128;       // FLANN leaves visited per query
  int iterations = 1000;  // RANSAC draws per object
  double eps3d = 0.01;    // metres
  int minCorrespondences = 5;
  unsigned seed = 1;                // RANSAC's random draws (the same input gives the same pose)
  double orientationSlackDeg = 20;  // see estimatePoses over several orientations
  // With a support plane: pairs drawn per object for poses resting on it (after the
  // `iterations` triples), and how far the face on the plane may be off it (metres: the
  // sensor's noise at range and the plane fit's error). On a quarter of the default dataset,
  // Willow-Vis F went 0.720 -> 0.736 / 0.742 / 0.745 / 0.743 with 500 / 1000 / 2000 / 4000
  // pairs, for 1 / 6 / 7 / 14 % more time per view; a gap of 1 or 2.5 cm found as many.
  int restingIterations = 2000;
  double restingGap = 0.015;
};

struct PoseCandidate {
  int object = -1;  // index into the model set's objects
  int score = 0;    // s_NN: test features consistent with the pose (Algorithm 1)
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  // model -> camera
  int correspondences = 0;
  std::vector<int> inliers;       // test feature indices
  std::vector<int> modelInliers;  // their model features (same order), of `object`'s SIFT model
  int orientation = 0;            // which of the test feature sets (estimatePoses' overload)
  // When `pose` is a resting fit's (resting_fit.h) rather than RANSAC's: its two shares.
  double fitExplained = std::numeric_limits<double>::quiet_NaN();
  double fitSeenThrough = std::numeric_limits<double>::quiet_NaN();
};

// Face k of a model (SiftIndex::faceLows, resting poses): the model axis +x, -x, +y, -y, +z, -z.
Eigen::Vector3d faceAxis(int k);

// The SIFT models of all objects in one index.
class SiftIndex {
 public:
  explicit SiftIndex(const ModelSet& models, const PoseParams& params = {});
  ~SiftIndex();
  SiftIndex(const SiftIndex&) = delete;
  SiftIndex& operator=(const SiftIndex&) = delete;

  // For each test feature, its nearest model feature of each object among the `neighbours`
  // found: (object index, model feature index), nearest first, at most one per object.
  // Checks `cancel` between blocks of test features.
  struct Match {
    int object, feature;
    float distance;
  };
  std::vector<std::vector<Match>> match(const Features& test,
                                        const ProgressSink* cancel = nullptr) const;
  const ModelSet& models() const { return models_; }
  // Per face (model axis +x, -x, +y, -y, +z, -z), how far object `object`'s model cloud reaches
  // below its origin along that axis: what rests on a plane when it lies on that face.
  const std::array<double, 6>& faceLows(int object) const;
  // Per model axis, whether object `object`'s model cloud is round about it (a can about its
  // own axis): its turns about that axis look alike to the shape.
  const std::array<bool, 3>& roundAxes(int object) const;

 private:
  struct Impl;
  const ModelSet& models_;
  PoseParams params_;
  std::unique_ptr<Impl> impl_;
};

// RANSAC per object for one cluster's SIFT features (points in the camera frame), best first.
// Objects with fewer than minCorrespondences correspondences are left out. With `support`, the
// plane the cluster stands on (n.p + d = 0, camera frame, n pointing up from the table, as
// segmentTabletop gives it), RANSAC also draws pairs for poses
// of the object resting on it on one of its faces (a model axis along the plane's normal, the
// model's extent along that axis on the plane): two right correspondences fix such a pose.
// Throws gts::Cancelled between objects once `cancel` is cancelled.
std::vector<PoseCandidate> estimatePoses(const SiftIndex& index, const Features& test,
                                         const PoseParams& params = {},
                                         const ProgressSink* cancel = nullptr,
                                         const Eigen::Vector4d* support = nullptr);

// The same over the cluster's SIFT features described at several orientations, set k turned by
// 360 k / n degrees (each set matched and its RANSAC run on its own): per object the best pose
// over the sets, best first. A pose from a set must show the object turned as the set is: the
// image up of the object's training views (TrainedObject::viewUp), projected by `camera` at the
// pose, within 180 / n + params.orientationSlackDeg of the set's turn (an up pointing at the
// camera, whose image turn is unknown, passes, as does an object whose views share no up). The
// turned sets otherwise hand every object n tries at a chance consensus.
std::vector<PoseCandidate> estimatePoses(const SiftIndex& index,
                                         const std::vector<Features>& orientations,
                                         const CameraIntrinsics& camera,
                                         const PoseParams& params = {},
                                         const ProgressSink* cancel = nullptr);

// That overload's merge, for sets whose estimatePoses is known already: perSet[k] is set k's
// (RANSAC is seeded per call, so a set's candidates need not be estimated twice).
std::vector<PoseCandidate> bestOverOrientations(
    const SiftIndex& index, const std::vector<std::vector<PoseCandidate>>& perSet,
    const CameraIntrinsics& camera, const PoseParams& params = {});

}  // namespace gts::detect
