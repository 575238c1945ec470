#pragma once
// Pose-based verification (Algorithm 2 of the paper): with a candidate pose, each test feature
// is carried into the object's frame, the model features of one modality within eps3d of it
// are looked up (a kd-tree over the model's points), and the test feature counts when one of
// them is within that modality's descriptor tolerance. One score per modality: SIFT, colour and
// shape.
#include <array>
#include <memory>
#include <vector>

#include "gts/detect/features.h"
#include "gts/detect/models.h"

namespace gts::detect {

// The descriptor distance under which two features count as the same (one per modality).
using Tolerances = std::array<float, kModalities>;

// The colour ratio of the colour ratio check: confirmed colour features over the cluster's
// features the pose puts on the object's surface, but over no fewer than half of all of them.
// A cluster that merged two touching objects holds the other's features too; over all of them
// neither object's colour could reach r_color. The floor keeps a pose that explains a sliver of
// the cluster from passing on that sliver.
double colorShare(int confirmed, int onSurface, int features);

// Spatial indices over every object's features of every modality, built once per model set.
class VerifyIndex {
 public:
  explicit VerifyIndex(const ModelSet& models);
  ~VerifyIndex();
  VerifyIndex(const VerifyIndex&) = delete;
  VerifyIndex& operator=(const VerifyIndex&) = delete;

  // Tolerances learnt from the models alone (never from test scenes). For each modality, two
  // distance samples per object: a feature to its nearest feature within `radius` (the same
  // surface point as another training view saw it: what a correct pose pairs up at test time),
  // and a feature to one at least 5 cm away (a wrong pose's pairs). The tolerance is the distance
  // that best tells them apart (the largest share of the first below it minus the share of the
  // second below it).
  Tolerances learnTolerances(double radius = 0.0025) const;

  // Algorithm 2 for object `object` (index into the model set) at `pose` (model -> camera):
  // per modality, the number of test features (points in the camera frame) confirmed. With
  // `onSurface`, also the number that have any model feature within eps3d: the part of the
  // cluster the pose puts on the object at all.
  std::array<int, kModalities> verify(int object, const Eigen::Isometry3d& pose,
                                      const std::array<const Features*, kModalities>& test,
                                      double eps3d, const Tolerances& tolerances,
                                      std::array<int, kModalities>* onSurface = nullptr) const;

  // The colour ratio check's threshold r_color, learnt from the models alone (the paper sets
  // it by leave-one-out over test scenes, which would tune it on the scenes being scored). Each
  // held-out training view (see ObjectTrainer) is verified with colour at its true pose against
  // its own object's colour model without the view's own rows (what a correct detection finds)
  // and against every other object's at the same pose (a wrong object: for a look-alike, whose
  // frame and shape are the same, exactly the confusion the check is for). r_color is halfway
  // between the lowest 1 % of the first and the highest 1 % of the second. `fallback` when the
  // models hold no held-out views.
  double learnColorRatio(double eps3d, float colorTolerance, double fallback = 0.5) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace gts::detect
