#pragma once
// Trained object models and the folder they are kept in. A models folder holds models.json (the
// format version, the dataset it was trained from, a hash of every training input, the
// parameters) and one binary file per object; it is never inside a dataset. A folder made by
// another version, from another dataset or from inputs that changed since is refused by name.
#include <Eigen/Core>
#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "gts/detect/features.h"

namespace gts {
class Dataset;
}

namespace gts::detect {

constexpr int kModelsVersion = 3;  // 2: descriptors on the masked image; 3: view_up

struct TrainingParams {
  // Stride 4 px: the 0.5 cm voxel grid keeps at most one feature per 4-5 px at training
  // distances anyway (the paper computes every pixel, then downsamples).
  FeatureParams features{4};
  double leaf = 0.005;         // voxel grid of each view's features and of the model cloud
  int holdOutEvery = 9;        // views 0, 9, 18, ... are also checked as held-out test views
  double holdOutEps3d = 0.01;  // the detector's default 3D tolerance (PoseParams::eps3d)
  int renderedViews = 40;      // rendered from the mesh of an object without training views
};

// One object's models, all in the object (model) frame, metres.
struct TrainedObject {
  int objectId = 0;
  std::string name;
  int trainingViews = 0;
  std::array<Features, kModalities> features;  // indexed by Modality
  std::vector<Eigen::Vector3f> cloud;          // model point cloud for verification
  std::vector<cv::Vec3b> cloudColor;           // BGR, one per cloud point
  // Held-out training views described as a test view would be (colour features, object frame),
  // with the rows [begin, end) their own view added to the colour model, to leave out when they
  // are checked against it (see learnColorRatio).
  struct HeldOutView {
    Features color;
    int begin = 0, end = 0;
  };
  std::vector<HeldOutView> heldOut;
  // The image's up direction (the camera's -y) of the training views, averaged, in the object
  // frame: how the upright SIFT descriptors saw the object (for Willow and BOP models, their z);
  // zero when the views' ups disagree (on average less than half aligned).
  Eigen::Vector3f viewUp = Eigen::Vector3f::UnitZ();
  const Features& of(Modality m) const { return features[static_cast<int>(m)]; }
};

struct ModelSet {
  std::filesystem::path dataset;  // the dataset root it was trained from, as given
  std::string inputHash;          // hex; see trainingInputHash()
  TrainingParams params;
  std::vector<TrainedObject> objects;
};

// A hash (hex) of the content of every file training reads (each object's training views and
// mesh) and of the training parameters: models trained from anything else are stale.
std::string trainingInputHash(const Dataset& dataset, const TrainingParams& params);

// Writes `set` into `folder` (staged beside it and renamed in when complete; an existing
// non-empty folder is replaced only with `force`). Throws gts::Error.
void writeModelSet(const ModelSet& set, const std::filesystem::path& folder, bool force);

// Reads a models folder. Throws gts::Error naming the folder or file when it is not a models
// folder, was written by another version, or is damaged.
ModelSet readModelSet(const std::filesystem::path& folder);

// Throws gts::Error naming `folder` unless `set` was trained from `dataset` as it is now (same
// training inputs, same parameters).
void requireCurrent(const ModelSet& set, const Dataset& dataset,
                    const std::filesystem::path& folder);

// Throws gts::Error naming `folder` when it lies inside `datasetRoot`: models are never written
// into a dataset.
void requireOutsideDataset(const std::filesystem::path& folder,
                           const std::filesystem::path& datasetRoot);

}  // namespace gts::detect
