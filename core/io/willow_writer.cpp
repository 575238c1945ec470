// Streaming writer of the TUW layout (see gts/io/willow_format.h for the files). Every file is
// written atomically as its part is handed over; the label sidecar, which collects the labels
// and gravity TUW files have no place for, is written by finish().
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>

#include "gts/common/error.h"
#include "gts/common/numbers.h"
#include "gts/io/atomic_file.h"
#include "gts/io/label_sidecar.h"
#include "gts/io/mesh_io.h"
#include "gts/io/pcd_io.h"
#include "gts/io/willow_format.h"
#include "mesh_formats.h"
#include "willow_layout.h"

namespace fs = std::filesystem;

namespace gts {
namespace {

using detail::objectFolderName;

std::string numberText(double v) {
  return formatNumber(v) + "\n";
}

// The cloud of a view as TUW wants it: organized XYZRGB. Views that have only depth (BOP) get
// their cloud through the pinhole model; views without colour are written black, since TUW
// tools read XYZRGB.
OrganizedCloud organizedCloud(const fs::path& file, const cv::Mat& xyz, const cv::Mat& depth,
                              const CameraIntrinsics& k, const cv::Mat& color) {
  OrganizedCloud c;
  if (!xyz.empty())
    c.xyz = xyz;
  else if (!depth.empty())
    c.xyz = cloudFromDepth(depth, k);
  else
    throw Error(file, "the view to write has neither a cloud nor a depth image");
  if (c.xyz.type() != CV_32FC3) throw Error(file, "the view's cloud is not CV_32FC3");
  c.color = color.empty() ? cv::Mat(c.xyz.size(), CV_8UC3, cv::Scalar::all(0)) : color;
  if (c.color.size() != c.xyz.size() || c.color.type() != CV_8UC3)
    throw Error(file, "the view's colour image is not BGR8 of its cloud's size (" +
                          std::to_string(c.xyz.cols) + "x" + std::to_string(c.xyz.rows) + ")");
  return c;
}

void makeFolder(const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw Error(dir, "cannot create the folder: " + ec.message());
}

class WillowWriter : public DatasetWriter {
 public:
  WillowWriter(fs::path root, const WriterOptions& options)
      : root_(std::move(root)), groundTruthOnly_(options.groundTruthOnly) {
    prepareOutputFolder(root_);
  }

  void writeModel(const ObjectModel& model, const Mesh& mesh, const cv::Mat& modelCloudXyz,
                  const cv::Mat& modelCloudColor) override {
    const fs::path dir = root_ / "models" / objectFolderName(model.id);
    makeFolder(dir);  // so that an object with neither mesh nor cloud is still listed
    if (!mesh.empty()) writePly(dir / "mesh.ply", mesh);
    OrganizedCloud cloud;
    if (!modelCloudXyz.empty()) {
      cloud.xyz = modelCloudXyz.reshape(3, int(modelCloudXyz.total()));
      if (!modelCloudColor.empty())
        cloud.color = modelCloudColor.reshape(3, int(modelCloudColor.total()));
    } else if (!mesh.vertices.empty()) {
      // TUW tools need a model cloud; the mesh vertices are the best one we have.
      cloud.xyz.create(int(mesh.vertices.size()), 1, CV_32FC3);
      if (mesh.colors.size() == mesh.vertices.size())
        cloud.color.create(cloud.xyz.rows, 1, CV_8UC3);
      for (int i = 0; i < cloud.xyz.rows; ++i) {
        const auto& v = mesh.vertices[i];
        cloud.xyz.at<cv::Vec3f>(i) = cv::Vec3f(v.x(), v.y(), v.z());
        if (!cloud.color.empty()) {
          const auto& c = mesh.colors[i];
          const auto byte = [](float x) {
            return uchar(std::lround(std::clamp(x, 0.f, 1.f) * 255));
          };
          cloud.color.at<cv::Vec3b>(i) = cv::Vec3b(byte(c.z()), byte(c.y()), byte(c.x()));
        }
      }
    }
    if (!cloud.xyz.empty()) writePcd(dir / "3D_model.pcd", cloud);
  }

  void writeTrainingView(const ObjectModel& model, int index,
                         const TrainingViewData& view) override {
    const fs::path dir = root_ / "models" / objectFolderName(model.id) / "views";
    const std::string n = detail::trainingStem(index);
    const fs::path cloudFile = dir / ("cloud_" + n + ".pcd");
    if (view.cloud.empty()) throw Error(cloudFile, "the training view to write has no cloud");
    writePcd(cloudFile, organizedCloud(cloudFile, view.cloud, {}, view.intrinsics, view.color));
    std::string indices;
    for (int i : view.objectIndices)
      indices += std::to_string(i) + "\n";
    writeTextAtomically(dir / ("object_indices_" + n + ".txt"), indices);
    writeTextAtomically(dir / ("pose_" + n + ".txt"), detail::poseText(view.cameraToObject));
    if (!view.color.empty()) detail::writePng(dir / ("cloud_" + n + ".png"), view.color);
  }

  void writeView(const SceneInfo& scene, const View& view) override {
    const std::string folder = detail::sceneFolderName(scene.id, scene.name);
    const std::string stem = detail::testCloudStem(view.viewId);
    const fs::path sceneDir = root_ / "test_set" / folder;
    const fs::path annDir = root_ / "annotations" / folder;
    if (!groundTruthOnly_) {
      const fs::path cloudFile = sceneDir / (stem + ".pcd");
      writePcd(cloudFile,
               organizedCloud(cloudFile, view.cloud, view.depth, view.intrinsics, view.color));
      if (view.cameraToScene)
        writeTextAtomically(sceneDir / ("pose_" + stem.substr(6) + ".txt"),
                            detail::poseText(*view.cameraToScene));
    }
    makeFolder(annDir);

    // K must be unique per object in a view (it is in the file name). Keep the instances' own
    // K when it is; number that object's instances 1, 2, ... when it is not.
    std::map<int, std::vector<int>> ksOf;
    for (const auto& inst : view.instances)
      ksOf[inst.objectId].push_back(inst.instanceIndex);
    std::map<int, bool> renumber;
    for (auto& [obj, ks] : ksOf)
      renumber[obj] = std::set<int>(ks.begin(), ks.end()).size() != ks.size() ||
                      *std::min_element(ks.begin(), ks.end()) < 0;
    std::map<int, int> next;
    for (GtInstance inst : view.instances) {
      if (renumber[inst.objectId]) inst.instanceIndex = ++next[inst.objectId];
      const std::string tail = "object_" + objectFolderName(inst.objectId).substr(7) + "_" +
                               std::to_string(inst.instanceIndex) + ".txt";
      writeTextAtomically(annDir / (stem + "_" + tail), detail::poseText(inst.pose));
      if (inst.visibleFraction)
        writeTextAtomically(annDir / (stem + "_occlusion_" + tail),
                            numberText(1.0 - *inst.visibleFraction));
      sidecar_.record(scene.id, view.viewId, inst);
    }
  }

  void setGravity(const Eigen::Vector3d& gravityInSceneFrame) override {
    sidecar_.gravity = gravityInSceneFrame;
  }
  void addImposter(const ImposterPlacement& imposter) override {
    sidecar_.imposters.push_back(imposter);
  }

  void finish() override { sidecar_.write(root_); }

 private:
  fs::path root_;
  bool groundTruthOnly_;
  LabelSidecar sidecar_;
};

}  // namespace

std::unique_ptr<DatasetWriter> makeWillowWriter(const fs::path& root,
                                                const WriterOptions& options) {
  return std::make_unique<WillowWriter>(root, options);
}

}  // namespace gts
