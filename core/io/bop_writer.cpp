// The BOP writer: images and meshes are written as they arrive, the JSON index files and the
// label sidecar only in finish(), so an interrupted export never looks like a complete dataset.
// The layout and the scene_gt_info policy are described in gts/io/bop_format.h.
#include <cmath>
#include <locale>
#include <map>
#include <optional>
#include <sstream>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "bop_images.h"
#include "bop_json.h"
#include "gts/common/error.h"
#include "gts/io/atomic_file.h"
#include "gts/io/bop_format.h"
#include "gts/io/label_sidecar.h"
#include "gts/io/mesh_io.h"
#include "gts/io/pcd_io.h"

namespace fs = std::filesystem;

namespace gts {
namespace {

using bop::id6;
using bop::json;

json cameraMatrixJson(const CameraIntrinsics& k) {
  return json::array({k.fx, 0.0, k.cx, 0.0, k.fy, k.cy, 0.0, 0.0, 1.0});
}

json bboxJson(const Eigen::Vector4i& b) {
  return json::array({b[0], b[1], b[2], b[3]});
}

// BOP toolkit style: one image id per line, ids in numeric order, compact values.
// The scene_gt_info record of one instance (see the policy in bop_format.h).
json gtInfoJson(const GtInstance& inst) {
  json info = json::object();
  if (inst.stats) {
    const VisibilityStats& s = *inst.stats;
    info["bbox_obj"] = bboxJson(s.bboxObj);
    info["bbox_visib"] = bboxJson(s.bboxVisib);
    info["px_count_all"] = s.pxCountAll;
    info["px_count_valid"] = s.pxCountValid;
    info["px_count_visib"] = s.pxCountVisib;
    info["visib_fract"] = s.visibFract;
  }
  // The instance's own fraction wins over the one in its stats: it is the current value (a
  // user may have recomputed it), the stats are what the source carried.
  if (inst.visibleFraction) info["visib_fract"] = *inst.visibleFraction;
  return info;
}

void requireFinitePose(const Eigen::Isometry3d& p, const std::string& what) {
  if (!p.matrix().allFinite()) throw Error("BOP writer: " + what + " has a non-finite pose");
}

class BopWriter : public DatasetWriter {
 public:
  BopWriter(fs::path root, const WriterOptions& options) : root_(std::move(root)) {
    if (options.groundTruthOnly)
      throw Error(root_, "the BOP layout cannot be written as ground truth only");
    prepareOutputFolder(root_);
  }

  void writeModel(const ObjectModel& model, const Mesh& mesh, const cv::Mat& modelCloudXyz,
                  const cv::Mat& modelCloudColor) override {
    const fs::path file = root_ / "models" / ("obj_" + id6(model.id) + ".ply");
    const Mesh written =
        mesh.empty() && !modelCloudXyz.empty() ? pointMesh(modelCloudXyz, modelCloudColor) : mesh;
    json info = json::object();
    if (!written.vertices.empty()) {
      writePly(file, written, 1000.0);
      const Eigen::Vector3f lo = written.minCorner(), hi = written.maxCorner();
      info["min_x"] = lo.x() * 1e3;
      info["min_y"] = lo.y() * 1e3;
      info["min_z"] = lo.z() * 1e3;
      info["size_x"] = (hi.x() - lo.x()) * 1e3;
      info["size_y"] = (hi.y() - lo.y()) * 1e3;
      info["size_z"] = (hi.z() - lo.z()) * 1e3;
    }
    // The source's diameter is kept when known so that a round trip does not change it.
    const double diameter = model.diameter > 0 ? model.diameter : written.diameter();
    if (diameter > 0) info["diameter"] = diameter * 1e3;
    if (!model.name.empty() && model.name != bop::defaultObjectName(model.id))
      info["name"] = model.name;
    if (!model.discreteSymmetries.empty()) {
      json list = json::array();
      for (const Eigen::Isometry3d& t : model.discreteSymmetries) {
        json m = json::array();
        for (int r = 0; r < 4; ++r)
          for (int c = 0; c < 4; ++c)
            m.push_back(r < 3 && c == 3 ? t(r, c) * 1e3 : t.matrix()(r, c));
        list.push_back(m);
      }
      info["symmetries_discrete"] = list;
    }
    if (!model.continuousSymmetries.empty()) {
      json list = json::array();
      for (const ContinuousSymmetry& c : model.continuousSymmetries)
        list.push_back({{"axis", {c.axis.x(), c.axis.y(), c.axis.z()}},
                        {"offset", {c.offset.x() * 1e3, c.offset.y() * 1e3, c.offset.z() * 1e3}}});
      info["symmetries_continuous"] = list;
    }
    modelsInfo_[model.id] = info;
  }

  void writeTrainingView(const ObjectModel& model, int index,
                         const TrainingViewData& view) override {
    const std::string what =
        "training view " + std::to_string(index) + " of object " + std::to_string(model.id);
    if (view.cloud.empty() || view.cloud.type() != CV_32FC3)
      throw Error("BOP writer: " + what + " has no organized CV_32FC3 cloud");
    requireFinitePose(view.cameraToObject, what);
    SceneFiles& scene = train_[model.id];
    if (scene.camera.count(index)) throw Error("BOP writer: " + what + " was written twice");
    const fs::path folder = root_ / "train" / id6(model.id);
    const cv::Size size = view.cloud.size();
    if (!view.color.empty()) {
      if (view.color.size() != size)
        throw Error("BOP writer: " + what + ": colour image and cloud differ in size");
      bop::writePng(folder / "rgb" / (id6(index) + ".png"), bgr(view.color));
    }
    const bop::BopDepth depth = bop::depthToBop(depthFromCloud(view.cloud));
    bop::writePng(folder / "depth" / (id6(index) + ".png"), depth.counts);

    cv::Mat mask = cv::Mat::zeros(size, CV_8U);
    for (int i : view.objectIndices) {
      if (i < 0 || i >= int(mask.total()))
        throw Error("BOP writer: " + what + ": object index " + std::to_string(i) +
                    " is outside the " + std::to_string(size.width) + "x" +
                    std::to_string(size.height) + " image");
      mask.at<uint8_t>(i / size.width, i % size.width) = 255;
    }
    bop::writePng(folder / "mask_visib" / (id6(index) + "_000000.png"), mask);

    scene.camera[index] = {{"cam_K", cameraMatrixJson(view.intrinsics)},
                           {"depth_scale", depth.depthScale}};
    const Eigen::Isometry3d modelToCamera = view.cameraToObject.inverse();
    scene.gt[index] = json::array({{{"cam_R_m2c", bop::rotationJson(modelToCamera)},
                                    {"cam_t_m2c", bop::translationMmJson(modelToCamera)},
                                    {"obj_id", model.id}}});
  }

  void writeView(const SceneInfo& sceneInfo, const View& view) override {
    const std::string what =
        "view " + std::to_string(view.viewId) + " of scene " + std::to_string(sceneInfo.id);
    SceneFiles& scene = test_[sceneInfo.id];
    if (scene.camera.count(view.viewId)) throw Error("BOP writer: " + what + " was written twice");
    const cv::Mat depthMetres =
        view.depth.empty() && !view.cloud.empty() ? depthFromCloud(view.cloud) : view.depth;
    if (view.color.empty() && depthMetres.empty())
      throw Error("BOP writer: " + what + " has neither a colour nor a depth image");
    const cv::Size size = view.color.empty() ? depthMetres.size() : view.color.size();
    if (!depthMetres.empty() && (depthMetres.size() != size || depthMetres.type() != CV_32F))
      throw Error("BOP writer: " + what + ": depth must be CV_32F of the colour image's size");
    // Checked before anything is written, so a refused view leaves no files behind.
    for (const GtInstance& inst : view.instances)
      requireFinitePose(inst.pose, what + ", object " + std::to_string(inst.objectId));
    if (view.cameraToScene) requireFinitePose(*view.cameraToScene, what + " (camera)");

    const fs::path folder = root_ / "test" / id6(sceneInfo.id);
    const std::string im = id6(view.viewId);
    // A view without colour still gets a (black) rgb image: BOP readers expect one per view.
    bop::writePng(folder / "rgb" / (im + ".png"),
                  view.color.empty() ? cv::Mat(cv::Mat::zeros(size, CV_8UC3)) : bgr(view.color));
    const bop::BopDepth depth =
        bop::depthToBop(depthMetres.empty() ? cv::Mat(cv::Mat::zeros(size, CV_32F)) : depthMetres);
    bop::writePng(folder / "depth" / (im + ".png"), depth.counts);

    json camera = {{"cam_K", cameraMatrixJson(view.intrinsics)}, {"depth_scale", depth.depthScale}};
    if (view.cameraToScene) {
      const Eigen::Isometry3d worldToCamera = view.cameraToScene->inverse();
      camera["cam_R_w2c"] = bop::rotationJson(worldToCamera);
      camera["cam_t_w2c"] = bop::translationMmJson(worldToCamera);
    }
    scene.camera[view.viewId] = camera;
    // camera.json is BOP's one camera of the whole dataset, and the reader checks images
    // against its size, so it is written only when every view has the same image size.
    if (!firstCamera_) {
      firstCamera_ = view.intrinsics;
      firstCamera_->width = size.width;
      firstCamera_->height = size.height;
      firstDepthScale_ = depth.depthScale;
    } else if (firstCamera_->width != size.width || firstCamera_->height != size.height) {
      uniformSize_ = false;
    }

    writeMasks(folder / "mask", im, view.masks, view.instances.size(), size, what);
    writeMasks(folder / "mask_visib", im, view.masksVisib, view.instances.size(), size, what);

    // K is implicit in BOP (the k-th instance of an object in scene_gt order), so the sidecar
    // records each instance under the K the reader will compute.
    json gt = json::array(), info = json::array();
    std::map<int, int> seen;
    for (const GtInstance& source : view.instances) {
      GtInstance inst = source;
      inst.instanceIndex = seen[inst.objectId]++;
      gt.push_back({{"cam_R_m2c", bop::rotationJson(inst.pose)},
                    {"cam_t_m2c", bop::translationMmJson(inst.pose)},
                    {"obj_id", inst.objectId}});
      info.push_back(gtInfoJson(inst));
      sidecar_.record(sceneInfo.id, view.viewId, inst);
    }
    scene.gt[view.viewId] = gt;
    scene.info[view.viewId] = info;
  }

  void setGravity(const Eigen::Vector3d& gravityInSceneFrame) override {
    sidecar_.gravity = gravityInSceneFrame;
  }
  void addImposter(const ImposterPlacement& imposter) override {
    sidecar_.imposters.push_back(imposter);
  }

  void finish() override {
    for (const auto& [id, scene] : test_)
      writeScene(root_ / "test" / id6(id), scene, true);
    for (const auto& [id, scene] : train_)
      writeScene(root_ / "train" / id6(id), scene, false);
    if (!modelsInfo_.empty())
      writeTextAtomically(root_ / "models" / "models_info.json", bop::dumpIndex(modelsInfo_));
    if (firstCamera_ && uniformSize_) {
      const CameraIntrinsics& k = *firstCamera_;
      const json camera = {{"cx", k.cx},
                           {"cy", k.cy},
                           {"fx", k.fx},
                           {"fy", k.fy},
                           {"width", k.width},
                           {"height", k.height},
                           {"depth_scale", firstDepthScale_}};
      writeTextAtomically(root_ / "camera.json", camera.dump(2) + "\n");
    }
    sidecar_.write(root_);
  }

 private:
  struct SceneFiles {
    std::map<int, json> camera, gt, info;
  };

  static cv::Mat bgr(const cv::Mat& color) {
    if (color.type() == CV_8UC3) return color;
    cv::Mat out;
    if (color.type() == CV_8UC1)
      cv::cvtColor(color, out, cv::COLOR_GRAY2BGR);
    else if (color.type() == CV_8UC4)
      cv::cvtColor(color, out, cv::COLOR_BGRA2BGR);
    else
      throw Error("BOP writer: colour images must be 8-bit BGR");
    return out;
  }

  // A vertex-only mesh of the model cloud, for objects known only as points.
  static Mesh pointMesh(const cv::Mat& xyz, const cv::Mat& color) {
    Mesh points;
    if (xyz.type() != CV_32FC3) throw Error("BOP writer: model clouds must be CV_32FC3");
    const bool hasColor = color.type() == CV_8UC3 && color.total() == xyz.total();
    for (int i = 0; i < int(xyz.total()); ++i) {
      const cv::Vec3f p = xyz.at<cv::Vec3f>(i);
      if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2])) continue;
      points.vertices.emplace_back(p[0], p[1], p[2]);
      if (hasColor) {
        const cv::Vec3b c = color.at<cv::Vec3b>(i);
        points.colors.emplace_back(c[2] / 255.f, c[1] / 255.f, c[0] / 255.f);
      }
    }
    return points;
  }

  static void writeMasks(const fs::path& folder, const std::string& im,
                         const std::vector<cv::Mat>& masks, std::size_t instances, cv::Size size,
                         const std::string& what) {
    if (masks.empty()) return;
    if (masks.size() != instances)
      throw Error("BOP writer: " + what + " has " + std::to_string(masks.size()) + " masks for " +
                  std::to_string(instances) + " instances");
    for (std::size_t i = 0; i < masks.size(); ++i) {
      if (masks[i].empty()) continue;
      if (masks[i].size() != size)
        throw Error("BOP writer: " + what + ": mask " + std::to_string(i) +
                    " differs in size from the image");
      bop::writePng(folder / (im + "_" + id6(int(i)) + ".png"), bop::binaryMask(masks[i]));
    }
  }

  static void writeScene(const fs::path& folder, const SceneFiles& scene, bool withInfo) {
    writeTextAtomically(folder / "scene_camera.json", bop::dumpIndex(scene.camera));
    writeTextAtomically(folder / "scene_gt.json", bop::dumpIndex(scene.gt));
    if (withInfo) writeTextAtomically(folder / "scene_gt_info.json", bop::dumpIndex(scene.info));
  }

  fs::path root_;
  std::map<int, json> modelsInfo_;
  std::map<int, SceneFiles> test_, train_;
  std::optional<CameraIntrinsics> firstCamera_;
  double firstDepthScale_ = bop::kDepthScale;
  bool uniformSize_ = true;
  LabelSidecar sidecar_;
};

}  // namespace

std::unique_ptr<DatasetWriter> makeBopWriter(const fs::path& root, const WriterOptions& options) {
  return std::make_unique<BopWriter>(root, options);
}

}  // namespace gts
