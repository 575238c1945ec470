#include "bop_training_views.h"

#include <algorithm>
#include <map>

#include <opencv2/imgcodecs.hpp>

#include "bop_images.h"
#include "bop_index.h"
#include "bop_json.h"
#include "file_exists.h"
#include "gts/common/error.h"
#include "gts/dataset/plausible.h"
#include "gts/io/bop_format.h"
#include "gts/io/pcd_io.h"

namespace fs = std::filesystem;

namespace gts::bop {

namespace {

std::string sizeText(const cv::Mat& m) {
  return std::to_string(m.cols) + "x" + std::to_string(m.rows);
}

// The mask of instance `k` of image `im`: mask_visib/ (what the camera saw), else mask/.
fs::path maskFile(const fs::path& scene, int im, std::size_t k) {
  const std::string name = id6(im) + "_" + id6(int(k)) + ".png";
  const fs::path visib = scene / "mask_visib" / name;
  return detail::fileExists(visib) ? visib : scene / "mask" / name;
}

}  // namespace

fs::path findTrainingSplit(const fs::path& root, const fs::path& testSplit) {
  std::vector<fs::path> candidates;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(root, ec))
    if (e.is_directory() && e.path().filename().string().rfind("train", 0) == 0 &&
        e.path() != testSplit && !sceneFolders(e.path()).empty())
      candidates.push_back(e.path());
  if (candidates.empty()) return {};
  std::sort(candidates.begin(), candidates.end(), [](const fs::path& a, const fs::path& b) {
    // train/ itself first, then by name.
    const bool ta = a.filename() == "train", tb = b.filename() == "train";
    return ta != tb ? ta : a < b;
  });
  return candidates.front();
}

void addTrainingViews(const fs::path& split, std::vector<ObjectModel>& models,
                      std::vector<std::string>& notes) {
  std::map<int, ObjectModel*> byId;
  for (ObjectModel& m : models)
    byId[m.id] = &m;
  std::map<int, int> unknown;  // object id -> instances without a model
  int added = 0;
  for (const auto& [sceneId, folder] : sceneFolders(split)) {
    const fs::path camFile = folder / "scene_camera.json", gtFile = folder / "scene_gt.json";
    if (!detail::fileExists(camFile) || !detail::fileExists(gtFile)) {
      notes.push_back("BOP: " + folder.string() +
                      " lacks scene_camera.json or scene_gt.json: no training views read there");
      continue;
    }
    const json cams = readJsonFile(camFile), gts = readJsonFile(gtFile);
    requireObject(cams, camFile, "");
    requireObject(gts, gtFile, "");
    const std::map<std::string, fs::path> colors = imagesIn(folder / "rgb");
    for (const auto& [key, list] : gts.items()) {
      const int im = idFromKey(key, gtFile);
      if (!cams.contains(key))
        throw Error(gtFile, "im_id " + key + " has no entry in " + camFile.string());
      const json& c = cams[key];
      const std::string where = "im_id " + key;
      const auto k = numbers(c, "cam_K", 9, camFile, where);
      CameraIntrinsics intrinsics;
      intrinsics.fx = k[0];
      intrinsics.cx = k[2];
      intrinsics.fy = k[4];
      intrinsics.cy = k[5];
      if (k[0] <= 0 || k[4] <= 0)
        throw Error(camFile, where + ": \"cam_K\" must have positive focal lengths");
      const double depthScale =
          c.contains("depth_scale") ? number(c, "depth_scale", camFile, where) : 1.0;
      if (depthScale <= 0) throw Error(camFile, where + ": \"depth_scale\" must be positive");
      if (!list.is_array()) throw Error(gtFile, where + ": expected a list of instances");
      const auto color = colors.find(id6(im));
      for (std::size_t i = 0; i < list.size(); ++i) {
        const std::string at = where + ", instance " + std::to_string(i);
        const int objectId = integer(list[i], "obj_id", gtFile, at);
        const Eigen::Isometry3d modelToCamera = pose(list[i], "cam_R_m2c", "cam_t_m2c", gtFile, at);
        const auto model = byId.find(objectId);
        if (model == byId.end()) {
          ++unknown[objectId];
          continue;
        }
        TrainingView v;
        v.color = color != colors.end() ? color->second : fs::path();
        v.depth = folder / "depth" / (id6(im) + ".png");
        v.mask = maskFile(folder, im, i);
        v.depthScale = depthScale;
        v.intrinsics = intrinsics;
        v.cameraToObject = modelToCamera.inverse();
        model->second->trainingViews.push_back(v);
        ++added;
      }
    }
  }
  notes.push_back("BOP: " + std::to_string(added) + " training views read from " +
                  split.filename().string() + "/");
  for (const auto& [id, n] : unknown)
    notes.push_back("BOP: " + std::to_string(n) + " training instances of object " +
                    std::to_string(id) + " in " + split.filename().string() +
                    "/ have no model and are not used");
}

TrainingViewData readBopTrainingView(const TrainingView& view) {
  if (view.depth.empty() || view.mask.empty() || !view.intrinsics || !view.cameraToObject)
    throw Error(view.depth, "not a BOP training view (depth, mask, camera and pose needed)");
  const cv::Mat counts = readImage(view.depth, cv::IMREAD_UNCHANGED);
  if (counts.type() != CV_16UC1)
    throw Error(view.depth,
                "depth must be a 16-bit single-channel PNG (BOP), found " + imageTypeText(counts));
  TrainingViewData data;
  data.intrinsics = *view.intrinsics;
  data.intrinsics.width = counts.cols;
  data.intrinsics.height = counts.rows;
  const std::string problem = problemWithIntrinsics(data.intrinsics);
  if (!problem.empty()) throw Error(view.depth, "its camera (cam_K): " + problem);
  data.cloud = cloudFromDepth(depthFromBop(counts, view.depthScale), data.intrinsics);
  if (!view.color.empty()) {
    data.color = readImage(view.color, cv::IMREAD_COLOR);
    if (data.color.size() != counts.size())
      throw Error(view.color, "is " + sizeText(data.color) + " but the depth image " +
                                  view.depth.filename().string() + " is " + sizeText(counts));
  } else {
    data.color = cv::Mat(counts.size(), CV_8UC3, cv::Scalar::all(128));  // depth-only dataset
  }
  const cv::Mat mask = readImage(view.mask, cv::IMREAD_GRAYSCALE);
  if (mask.size() != counts.size())
    throw Error(view.mask, "is " + sizeText(mask) + " but the depth image " +
                               view.depth.filename().string() + " is " + sizeText(counts));
  for (int i = 0; i < int(mask.total()); ++i)
    if (mask.data[i]) data.objectIndices.push_back(i);
  data.cameraToObject = *view.cameraToObject;
  return data;
}

}  // namespace gts::bop
