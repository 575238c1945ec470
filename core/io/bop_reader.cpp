// The BOP reader. Opening parses only the JSON index files (models_info, and scene_camera /
// scene_gt / scene_gt_info of each scene of one split); images are read when a view is loaded.
// Ground truth is parsed at open, because it is small and a bad file should be reported when the
// dataset is opened rather than in the middle of a batch run.
#include <algorithm>
#include <map>
#include <optional>
#include <set>

#include <opencv2/imgcodecs.hpp>

#include "bop_images.h"
#include "bop_index.h"
#include "bop_json.h"
#include "bop_training_views.h"
#include "file_exists.h"
#include "gts/common/error.h"
#include "gts/common/numbers.h"
#include "gts/dataset/plausible.h"
#include "gts/io/bop_format.h"
#include "gts/io/label_sidecar.h"
#include "gts/io/mesh_io.h"
#include "gts/io/open_dataset.h"
#include "gts/io/pcd_io.h"

namespace fs = std::filesystem;

namespace gts {
namespace {

using bop::id6;
using bop::json;
using Key = std::pair<int, int>;  // (scene id, im_id)

std::string sizeText(const cv::Mat& m) {
  return std::to_string(m.cols) + "x" + std::to_string(m.rows);
}

void applyGtInfo(const json& entry, GtInstance& inst, const fs::path& file,
                 const std::string& where) {
  bop::requireObject(entry, file, where);
  if (entry.contains("visib_fract")) {
    const double f = bop::number(entry, "visib_fract", file, where);
    if (f < -1e-9 || f > 1 + 1e-9)
      throw Error(file, where + ": \"visib_fract\" must lie in [0, 1], found " + formatNumber(f));
    inst.visibleFraction = std::clamp(f, 0.0, 1.0);
  }
  const char* keys[] = {"bbox_obj",       "bbox_visib",     "px_count_all",
                        "px_count_valid", "px_count_visib", "visib_fract"};
  if (!std::all_of(std::begin(keys), std::end(keys),
                   [&](const char* k) { return entry.contains(k); }))
    return;  // an incomplete record gives the fraction only (see bop_format.h)
  VisibilityStats s;
  const auto bo = bop::numbers(entry, "bbox_obj", 4, file, where);
  const auto bv = bop::numbers(entry, "bbox_visib", 4, file, where);
  s.bboxObj = Eigen::Vector4i(int(bo[0]), int(bo[1]), int(bo[2]), int(bo[3]));
  s.bboxVisib = Eigen::Vector4i(int(bv[0]), int(bv[1]), int(bv[2]), int(bv[3]));
  s.pxCountAll = bop::integer(entry, "px_count_all", file, where);
  s.pxCountValid = bop::integer(entry, "px_count_valid", file, where);
  s.pxCountVisib = bop::integer(entry, "px_count_visib", file, where);
  s.visibFract = *inst.visibleFraction;
  inst.stats = s;
}

struct ViewCamera {
  CameraIntrinsics k;  // width/height filled when the view loads
  std::vector<GtInstance> instances;
};

class BopBackend : public DatasetBackend {
 public:
  std::map<Key, ViewCamera> views;
  std::optional<cv::Size> cameraJsonSize;  // from camera.json, when present

  std::string formatName() const override { return "bop"; }

  std::vector<GtInstance> loadInstances(const SceneInfo& scene,
                                        const ViewInfo& view) const override {
    return entry(scene, view).instances;
  }

  Mesh loadMesh(const ObjectModel& model) const override {
    if (model.meshFile.empty())
      throw Error("BOP: object " + std::to_string(model.id) + " (" + model.name +
                  ") has no mesh file");
    return readMesh(model.meshFile, 1e-3);
  }

  View loadView(const SceneInfo& scene, const ViewInfo& info) const override {
    const ViewCamera& cam = entry(scene, info);
    View v;
    v.sceneId = scene.id;
    v.viewId = info.id;
    v.color = bop::readImage(info.color, cv::IMREAD_COLOR);
    // Unchanged, so that a colour or 8-bit image given as depth is refused rather than turned
    // into grey levels read as millimetres.
    const cv::Mat counts = bop::readImage(info.depth, cv::IMREAD_UNCHANGED);
    if (counts.type() != CV_16UC1)
      throw Error(info.depth, "depth must be a 16-bit single-channel PNG (BOP), found " +
                                  bop::imageTypeText(counts));
    if (counts.size() != v.color.size())
      throw Error(info.depth, "is " + sizeText(counts) + " but the colour image " +
                                  info.color.filename().string() + " is " + sizeText(v.color));
    if (cameraJsonSize && *cameraJsonSize != v.color.size())
      throw Error(info.color, "is " + sizeText(v.color) + " but camera.json says " +
                                  std::to_string(cameraJsonSize->width) + "x" +
                                  std::to_string(cameraJsonSize->height));
    v.intrinsics = cam.k;
    v.intrinsics.width = v.color.cols;
    v.intrinsics.height = v.color.rows;
    if (cam.k.cx < 0 || cam.k.cx > v.color.cols || cam.k.cy < 0 || cam.k.cy > v.color.rows)
      throw Error(info.color, "is " + sizeText(v.color) + " but the principal point of cam_K in " +
                                  (scene.folder / "scene_camera.json").string() +
                                  " lies outside it (wrong image size?)");
    const std::string problem = problemWithIntrinsics(v.intrinsics);
    if (!problem.empty())
      throw Error(scene.folder / "scene_camera.json",
                  "im_id " + std::to_string(info.id) + ": \"cam_K\": " + problem);
    v.depth = bop::depthFromBop(counts, info.depthScale);
    v.cloud = cloudFromDepth(v.depth, v.intrinsics);
    v.cameraToScene = info.cameraToScene;
    v.instances = cam.instances;
    v.masks = readMasks(scene.folder / "mask", info.id, v);
    v.masksVisib = readMasks(scene.folder / "mask_visib", info.id, v);
    return v;
  }

 private:
  const ViewCamera& entry(const SceneInfo& scene, const ViewInfo& view) const {
    auto it = views.find({scene.id, view.id});
    if (it == views.end())
      throw Error(scene.folder, "no image " + std::to_string(view.id) + " in this BOP scene");
    return it->second;
  }

  // One mask per instance when any exists (empty cv::Mat for the missing ones), else none.
  static std::vector<cv::Mat> readMasks(const fs::path& folder, int imId, const View& v) {
    std::vector<cv::Mat> masks(v.instances.size());
    bool any = false;
    for (std::size_t i = 0; i < masks.size(); ++i) {
      const fs::path file = folder / (id6(imId) + "_" + id6(int(i)) + ".png");
      if (!detail::fileExists(file)) continue;
      masks[i] = bop::readImage(file, cv::IMREAD_GRAYSCALE);
      if (masks[i].size() != v.color.size())
        throw Error(file, "is " + sizeText(masks[i]) + " but the image is " + sizeText(v.color));
      any = true;
    }
    return any ? masks : std::vector<cv::Mat>();
  }
};

SceneInfo readScene(int sceneId, const fs::path& folder, const LabelSidecar& sidecar,
                    BopBackend& backend, std::set<int>& objectIds) {
  SceneInfo scene;
  scene.id = sceneId;
  scene.name = folder.filename().string();
  scene.folder = folder;

  const fs::path camFile = folder / "scene_camera.json";
  if (!detail::fileExists(camFile))
    throw Error(camFile, "file does not exist (every BOP scene folder needs one)");
  const json cams = bop::readJsonFile(camFile);
  bop::requireObject(cams, camFile, "");
  std::map<std::string, fs::path> colors = bop::imagesIn(folder / "rgb");
  if (colors.empty()) colors = bop::imagesIn(folder / "gray");
  for (const auto& [key, c] : cams.items()) {
    ViewInfo view;
    view.id = bop::idFromKey(key, camFile);
    const std::string where = "im_id " + key;
    const auto k = bop::numbers(c, "cam_K", 9, camFile, where);
    ViewCamera& cam = backend.views[{sceneId, view.id}];
    cam.k.fx = k[0];
    cam.k.cx = k[2];
    cam.k.fy = k[4];
    cam.k.cy = k[5];
    if (k[0] <= 0 || k[4] <= 0)
      throw Error(camFile, where + ": \"cam_K\" must have positive focal lengths");
    view.depthScale = c.contains("depth_scale") ? bop::number(c, "depth_scale", camFile, where) : 1;
    if (view.depthScale <= 0) throw Error(camFile, where + ": \"depth_scale\" must be positive");
    if (c.contains("cam_R_w2c") || c.contains("cam_t_w2c"))
      view.cameraToScene = bop::pose(c, "cam_R_w2c", "cam_t_w2c", camFile, where).inverse();
    const std::string im = id6(view.id);
    auto color = colors.find(im);
    view.color = color != colors.end() ? color->second : folder / "rgb" / (im + ".png");
    view.depth = folder / "depth" / (im + ".png");
    if (backend.cameraJsonSize) {
      view.intrinsics = cam.k;
      view.intrinsics->width = backend.cameraJsonSize->width;
      view.intrinsics->height = backend.cameraJsonSize->height;
    }
    scene.views.push_back(view);
  }
  std::sort(scene.views.begin(), scene.views.end(),
            [](const ViewInfo& a, const ViewInfo& b) { return a.id < b.id; });

  const fs::path gtFile = folder / "scene_gt.json";
  if (!detail::fileExists(gtFile)) return scene;  // a split without ground truth
  const json gts = bop::readJsonFile(gtFile);
  bop::requireObject(gts, gtFile, "");
  const fs::path infoFile = folder / "scene_gt_info.json";
  const json infos = detail::fileExists(infoFile) ? bop::readJsonFile(infoFile) : json::object();
  bop::requireObject(infos, infoFile, "");
  for (const auto& [key, list] : gts.items()) {
    const int imId = bop::idFromKey(key, gtFile);
    auto cam = backend.views.find({sceneId, imId});
    if (cam == backend.views.end())
      throw Error(gtFile, "im_id " + key + " has no entry in " + camFile.string());
    if (!list.is_array()) throw Error(gtFile, "im_id " + key + ": expected a list of instances");
    const json* info = infos.contains(key) ? &infos[key] : nullptr;
    if (info && (!info->is_array() || info->size() != list.size()))
      throw Error(infoFile, "im_id " + key + ": expected a list of " + std::to_string(list.size()) +
                                " entries, as in scene_gt.json");
    std::map<int, int> seen;
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string where = "im_id " + key + ", instance " + std::to_string(i);
      GtInstance inst;
      inst.objectId = bop::integer(list[i], "obj_id", gtFile, where);
      inst.instanceIndex = seen[inst.objectId]++;
      inst.pose = bop::pose(list[i], "cam_R_m2c", "cam_t_m2c", gtFile, where);
      if (info) applyGtInfo((*info)[i], inst, infoFile, where);
      sidecar.apply(sceneId, imId, inst);
      objectIds.insert(inst.objectId);
      cam->second.instances.push_back(inst);
    }
  }
  return scene;
}

std::optional<cv::Size> readCameraJsonSize(const fs::path& root) {
  const fs::path file = root / "camera.json";
  if (!detail::fileExists(file)) return std::nullopt;
  const json j = bop::readJsonFile(file);
  if (!j.contains("width") || !j.contains("height")) return std::nullopt;
  return cv::Size(bop::integer(j, "width", file, ""), bop::integer(j, "height", file, ""));
}

}  // namespace

std::unique_ptr<Dataset> openBopDataset(const fs::path& root) {
  std::error_code ec;
  if (!fs::exists(root, ec)) throw Error(root, "folder does not exist");
  if (!fs::is_directory(root, ec)) throw Error(root, "is not a folder");
  std::vector<std::string> notes;
  const LabelSidecar sidecar = LabelSidecar::read(root);
  std::vector<ObjectModel> models = bop::readModels(root, notes);
  auto backend = std::make_unique<BopBackend>();
  backend->cameraJsonSize = readCameraJsonSize(root);

  std::vector<SceneInfo> scenes;
  std::set<int> objectIds;
  const fs::path split = bop::findSplit(root, notes);
  if (split.empty())
    notes.push_back("BOP: no scene folders found (test*/, val*/ or the root)");
  else
    for (const auto& [id, folder] : bop::sceneFolders(split))
      scenes.push_back(readScene(id, folder, sidecar, *backend, objectIds));
  if (const fs::path train = bop::findTrainingSplit(root, split); !train.empty())
    bop::addTrainingViews(train, models, notes);

  for (int id : objectIds) {
    if (std::any_of(models.begin(), models.end(), [&](const ObjectModel& m) { return m.id == id; }))
      continue;
    ObjectModel m;
    m.id = id;
    m.name = bop::defaultObjectName(id);
    models.push_back(m);
    notes.push_back("BOP: object " + std::to_string(id) + " is annotated but has no model");
  }
  std::sort(models.begin(), models.end(),
            [](const ObjectModel& a, const ObjectModel& b) { return a.id < b.id; });

  auto dataset =
      std::make_unique<Dataset>(root, std::move(backend), std::move(models), std::move(scenes));
  dataset->gravity = sidecar.gravity;
  dataset->imposters = sidecar.imposters;
  dataset->notes = std::move(notes);
  return dataset;
}

}  // namespace gts
