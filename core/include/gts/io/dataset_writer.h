#pragma once
// Streaming writers of whole datasets: parts are written as they are handed over, so a generator
// or a converter never holds more than one view in memory. finish() writes the index files.
#include <filesystem>
#include <memory>
#include <optional>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core/mat.hpp>

#include "gts/dataset/mesh.h"
#include "gts/dataset/types.h"

namespace gts {

enum class DatasetFormat { Willow, Bop, PcdFolder };
const char* toString(DatasetFormat f);
DatasetFormat datasetFormatFromString(const std::string& s);  // "willow"/"tuw", "bop", "pcd"

// One training view of an object, in memory.
struct TrainingViewData {
  CameraIntrinsics intrinsics;
  cv::Mat color;                     // BGR8
  cv::Mat cloud;                     // CV_32FC3 camera frame, NaN = none
  std::vector<int> objectIndices;    // row-major pixel indices of the object
  Eigen::Isometry3d cameraToObject;  // maps the view's points into the model frame
};

class DatasetWriter {
 public:
  virtual ~DatasetWriter() = default;
  // An object: its mesh (may be empty when only a cloud is known) and model cloud (N x 1, may
  // be empty).
  virtual void writeModel(const ObjectModel& model, const Mesh& mesh, const cv::Mat& modelCloudXyz,
                          const cv::Mat& modelCloudColor) = 0;
  virtual void writeTrainingView(const ObjectModel& model, int index,
                                 const TrainingViewData& view) = 0;
  // A test view with its ground truth (instances, their stats and masks when present).
  virtual void writeView(const SceneInfo& scene, const View& view) = 0;
  virtual void setGravity(const Eigen::Vector3d& gravityInSceneFrame) = 0;
  // An imposter standing in a scene (kept in the label sidecar: no standard layout has a place).
  virtual void addImposter(const ImposterPlacement& imposter) = 0;
  // Index files (BOP json, label sidecar). Nothing of the dataset is complete before this.
  virtual void finish() = 0;
};

struct WriterOptions {
  // convertDataset: replace a non-empty output folder once the new one is complete. A writer
  // itself never deletes: it refuses a non-empty folder.
  bool force = false;
  // TUW only: writeView writes just the view's ground truth (annotation files; the label sidecar
  // at finish()), not its cloud and camera pose, so a label-set variant can share the clouds of
  // a complete copy (gts/export links them). The BOP writer refuses it: its index files need
  // every image.
  bool groundTruthOnly = false;
};

std::unique_ptr<DatasetWriter> makeDatasetWriter(DatasetFormat format,
                                                 const std::filesystem::path& root,
                                                 const WriterOptions& options = {});

}  // namespace gts
