#pragma once
// The value types of a dataset: objects, ground-truth instances, views and scenes.
#include <Eigen/Geometry>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "gts/dataset/camera.h"

namespace gts {

enum class VisibilityLabel { Unknown, Visible, Partial, FullyOccluded, Ignore };
enum class Provenance { Source, Auto, Manual };

const char* toString(VisibilityLabel l);
const char* toString(Provenance p);
// Parses the names toString() gives; throws gts::Error on anything else.
VisibilityLabel visibilityLabelFromString(const std::string& s);
Provenance provenanceFromString(const std::string& s);

// One training view of an object (TUW: models/object_NN/views/).
// One training view of an object, as its layout stores it. TUW: cloud, indices and pose files
// (colour PNG optional). BOP (train*/NNNNNN/): colour, depth and the object's visible mask as
// images, the camera and the pose from the scene's JSON index (read at open).
struct TrainingView {
  std::filesystem::path cloud;                      // TUW: organized XYZRGB PCD
  std::filesystem::path indices;                    // TUW: object pixel indices (txt or PCD)
  std::filesystem::path pose;                       // TUW: 4x4 pose file
  std::filesystem::path color;                      // PNG, when the layout has one
  std::filesystem::path depth;                      // BOP: 16-bit depth PNG
  std::filesystem::path mask;                       // BOP: the object's mask_visib (or mask) PNG
  double depthScale = 1.0;                          // BOP: depth unit in mm
  std::optional<CameraIntrinsics> intrinsics;       // BOP: cam_K (size from the images)
  std::optional<Eigen::Isometry3d> cameraToObject;  // BOP: the inverse of scene_gt's pose
};

// A continuous rotational symmetry of a model (BOP models_info "symmetries_continuous"): about
// `axis` through `offset` (model frame, metres).
struct ContinuousSymmetry {
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
};

struct ObjectModel {
  int id = 0;                       // object_NN / obj_id
  std::string name;                 // human name, e.g. "object_07" or "cereal_box"
  std::filesystem::path meshFile;   // PLY / OBJ, or empty
  std::filesystem::path cloudFile;  // 3D_model.pcd, or empty
  std::vector<TrainingView> trainingViews;
  double diameter = 0.0;  // metres, 0 when unknown
  // Transformations that leave the model looking the same (BOP models_info; for the pose
  // errors MSSD, MSPD and VSD): model-frame isometries, metres.
  std::vector<Eigen::Isometry3d> discreteSymmetries;
  std::vector<ContinuousSymmetry> continuousSymmetries;
};

// BOP-style visibility statistics of one instance in one view.
struct VisibilityStats {
  int pxCountAll = 0, pxCountValid = 0, pxCountVisib = 0;
  double visibFract = 0.0;
  Eigen::Vector4i bboxObj{-1, -1, 0, 0};  // x, y, w, h (BOP)
  Eigen::Vector4i bboxVisib{-1, -1, 0, 0};
};

// An object standing in a scene that is none of the dataset's objects (the generator's
// imposters). It is not ground truth; a detection on it is a false positive of its own kind,
// which `score` counts.
struct ImposterPlacement {
  int sceneId = 0;   // SceneInfo::id
  std::string name;  // e.g. the generator's catalogue name
  Eigen::Isometry3d modelToScene = Eigen::Isometry3d::Identity();
  Eigen::AlignedBox3d bounds;  // in its model frame, metres
};

struct GtInstance {
  int objectId = 0;
  int instanceIndex = 0;  // K in TUW names: the k-th instance of this object in the view
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  // model -> camera, metres
  VisibilityLabel label = VisibilityLabel::Unknown;
  std::optional<double> visibleFraction;  // in [0, 1] when known
  Provenance provenance = Provenance::Source;
  std::optional<VisibilityStats> stats;  // when the dataset carries BOP-style info
};

// Where a view's data lives on disk; cheap to hold for every view of a dataset.
struct ViewInfo {
  int id = 0;                                      // 10-digit TUW cloud number / BOP im_id
  std::filesystem::path cloud;                     // organized PCD (TUW, PCD folder)
  std::filesystem::path color;                     // colour image (BOP)
  std::filesystem::path depth;                     // depth image (BOP)
  std::optional<CameraIntrinsics> intrinsics;      // when known without loading the view
  std::optional<Eigen::Isometry3d> cameraToScene;  // camera pose in the scene frame
  double depthScale = 1.0;                         // BOP: depth unit in mm
};

struct SceneInfo {
  int id = 0;        // T_NN / BOP scene id
  std::string name;  // folder name, e.g. "T_01_willow_dataset" or "000001"
  std::filesystem::path folder;
  std::vector<ViewInfo> views;
};

// A loaded view: images, organized cloud, camera and its ground truth.
struct View {
  int sceneId = 0, viewId = 0;
  CameraIntrinsics intrinsics;
  cv::Mat color;  // BGR8, height x width
  cv::Mat depth;  // CV_32F metres, 0 = no measurement
  cv::Mat cloud;  // CV_32FC3 camera-frame XYZ, NaN = no measurement
  std::optional<Eigen::Isometry3d> cameraToScene;
  std::vector<GtInstance> instances;
  std::vector<cv::Mat> masks;       // per instance CV_8U (BOP mask/), when present
  std::vector<cv::Mat> masksVisib;  // per instance CV_8U (BOP mask_visib/), when present
};

}  // namespace gts
