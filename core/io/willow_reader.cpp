// Opening a TUW (Willow / Challenge) dataset: only folder listings and a few small text files
// (camera poses, one training pose to learn its spelling) are read here; clouds, annotations and
// meshes are parsed by WillowBackend when asked for, so a dataset of any size opens at once.
#include <algorithm>
#include <map>
#include <regex>

#include "gts/common/error.h"
#include "gts/common/numbers.h"
#include "gts/io/label_sidecar.h"
#include "gts/io/open_dataset.h"
#include "willow_backend.h"
#include "willow_layout.h"

namespace fs = std::filesystem;

namespace gts {
namespace {

using detail::numberAfter;
using detail::WillowAnnotationFiles;

std::vector<fs::path> sortedEntries(const fs::path& dir) {
  std::vector<fs::path> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec))
    out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

bool isFile(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec);
}

bool isDir(const fs::path& p) {
  std::error_code ec;
  return fs::is_directory(p, ec);
}

// mesh.ply, else mesh.obj, else the first *.ply or *.obj of the object folder.
fs::path findMesh(const fs::path& folder) {
  for (const char* name : {"mesh.ply", "mesh.obj"})
    if (isFile(folder / name)) return folder / name;
  for (const char* ext : {".ply", ".obj"})
    for (const auto& e : sortedEntries(folder))
      if (isFile(e) && e.extension() == ext) return e;
  return {};
}

struct Listing {
  std::vector<std::string> notes;
  int indexPcds = 0, extraPoseNumbers = 0;
};

std::vector<TrainingView> listTrainingViews(const fs::path& views, Listing& listing) {
  std::vector<std::pair<int, TrainingView>> found;
  for (const auto& e : sortedEntries(views)) {
    if (e.extension() != ".pcd") continue;
    const auto index = numberAfter(e.stem().string(), "cloud_");
    if (!index) continue;
    const std::string n = e.stem().string().substr(6);  // the digits as spelled in the file
    TrainingView tv;
    tv.cloud = e;
    if (isFile(views / ("object_indices_" + n + ".txt"))) {
      tv.indices = views / ("object_indices_" + n + ".txt");
    } else if (isFile(views / ("object_indices_" + n + ".pcd"))) {
      tv.indices = views / ("object_indices_" + n + ".pcd");
      ++listing.indexPcds;
    }
    if (isFile(views / ("pose_" + n + ".txt"))) tv.pose = views / ("pose_" + n + ".txt");
    if (isFile(views / ("cloud_" + n + ".png"))) tv.color = views / ("cloud_" + n + ".png");
    found.emplace_back(*index, tv);
  }
  std::stable_sort(found.begin(), found.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<TrainingView> out;
  for (auto& f : found)
    out.push_back(std::move(f.second));
  return out;
}

std::vector<ObjectModel> listModels(const fs::path& modelsDir, Listing& listing) {
  std::vector<ObjectModel> models;
  std::vector<std::string> skipped;
  for (const auto& dir : sortedEntries(modelsDir)) {
    if (!isDir(dir)) continue;
    const auto id = numberAfter(dir.filename().string(), "object_");
    if (!id) {
      skipped.push_back(dir.filename().string());
      continue;
    }
    ObjectModel m;
    m.id = *id;
    m.name = dir.filename().string();
    if (isFile(dir / "3D_model.pcd")) m.cloudFile = dir / "3D_model.pcd";
    m.meshFile = findMesh(dir);
    m.trainingViews = listTrainingViews(dir / "views", listing);
    models.push_back(std::move(m));
  }
  if (!skipped.empty())
    listing.notes.push_back("Skipped " + std::to_string(skipped.size()) + " folder(s) in " +
                            modelsDir.string() + " not named object_NN (e.g. " + skipped[0] + ").");
  std::stable_sort(models.begin(), models.end(),
                   [](const ObjectModel& a, const ObjectModel& b) { return a.id < b.id; });
  return models;
}

// The annotation files of one scene folder, grouped by the cloud stem they belong to.
std::map<std::string, std::map<std::pair<int, int>, WillowAnnotationFiles>> listAnnotations(
    const fs::path& folder, int& unrecognised) {
  // cloud_XXXXXXXXXX_object_NN_K.txt, cloud_..._occlusion_object_NN_K.txt, and the variant
  // cloud_..._object_NN_K_occlusion.txt seen in some copies.
  static const std::regex pose(R"(^(.+?)_object_(\d+)_(\d+)\.txt$)");
  static const std::regex occ(R"(^(.+?)_occlusion_object_(\d+)_(\d+)\.txt$)");
  static const std::regex occ2(R"(^(.+?)_object_(\d+)_(\d+)_occlusion\.txt$)");
  std::map<std::string, std::map<std::pair<int, int>, WillowAnnotationFiles>> out;
  for (const auto& f : sortedEntries(folder)) {
    const std::string name = f.filename().string();
    std::smatch m;
    bool isOcclusion = false;
    if (std::regex_match(name, m, occ) || std::regex_match(name, m, occ2)) {
      isOcclusion = true;
    } else if (!std::regex_match(name, m, pose)) {
      ++unrecognised;
      continue;
    }
    const std::optional<int> obj = parseInt(m[2].str()), k = parseInt(m[3].str());
    if (!obj || !k)
      throw Error(f, "object number " + m[2].str() + " or instance index " + m[3].str() +
                         " in the file name is too large (at most 2147483647)");
    WillowAnnotationFiles& a = out[m[1].str()][{*obj, *k}];
    a.objectId = *obj;
    a.instanceIndex = *k;
    (isOcclusion ? a.occlusion : a.pose) = f;
  }
  return out;
}

SceneInfo listScene(const fs::path& dir, int id, const fs::path& annotationsRoot,
                    std::map<fs::path, std::vector<WillowAnnotationFiles>>& annotations,
                    Listing& listing) {
  SceneInfo scene;
  scene.id = id;
  scene.name = dir.filename().string();
  scene.folder = dir;
  for (const auto& e : sortedEntries(dir)) {
    if (e.extension() != ".pcd") continue;
    const auto viewId = numberAfter(e.stem().string(), "cloud_");
    if (!viewId) continue;
    ViewInfo v;
    v.id = *viewId;
    v.cloud = e;
    const fs::path pose = dir / ("pose_" + e.stem().string().substr(6) + ".txt");
    if (isFile(pose)) v.cameraToScene = detail::readPoseFile(pose);
    scene.views.push_back(v);
  }
  std::stable_sort(scene.views.begin(), scene.views.end(),
                   [](const ViewInfo& a, const ViewInfo& b) { return a.id < b.id; });

  const fs::path annDir = annotationsRoot.empty() ? fs::path() : annotationsRoot / scene.name;
  if (annDir.empty() || !isDir(annDir)) return scene;
  int unrecognised = 0, orphans = 0, withoutPose = 0;
  auto byStem = listAnnotations(annDir, unrecognised);
  for (const ViewInfo& v : scene.views) {
    auto it = byStem.find(v.cloud.stem().string());
    if (it == byStem.end()) continue;
    auto& list = annotations[v.cloud];
    for (auto& [key, files] : it->second) {
      if (files.pose.empty()) {
        ++withoutPose;
        continue;
      }
      list.push_back(files);
    }
    byStem.erase(it);
  }
  for (const auto& rest : byStem)
    orphans += int(rest.second.size());
  if (unrecognised || orphans || withoutPose)
    listing.notes.push_back(
        "In " + annDir.string() + ": ignored " + std::to_string(unrecognised) +
        " file(s) not named like cloud_XXXXXXXXXX_object_NN_K.txt, " + std::to_string(orphans) +
        " annotation(s) of clouds that are not in the test set, and " +
        std::to_string(withoutPose) + " occlusion file(s) without a pose file.");
  return scene;
}

}  // namespace

std::unique_ptr<Dataset> openWillowDataset(const fs::path& root) {
  if (!isDir(root)) throw Error(root, "dataset folder does not exist");
  detail::WillowRoots roots = detail::findWillowRoots(root);
  if (roots.models.empty() && roots.testSet.empty())
    throw Error(root,
                "not a TUW (Willow / Challenge) dataset: found neither models/ nor "
                "test_set/ (nor willow_models/, willow_test_set/ or challenge_*)");
  Listing listing;
  listing.notes = roots.notes;

  std::vector<ObjectModel> models;
  if (!roots.models.empty())
    models = listModels(roots.models, listing);
  else
    listing.notes.push_back("No models folder: the dataset has no object models.");
  if (listing.indexPcds)
    listing.notes.push_back(std::to_string(listing.indexPcds) +
                            " training view(s) give their object indices as a PCD file with an "
                            "idx field (the distributed spelling) instead of a text file.");
  // The distributed training poses carry one extra leading number; peek at one to say so.
  for (const auto& m : models) {
    if (m.trainingViews.empty() || m.trainingViews[0].pose.empty()) continue;
    try {
      if (detail::readNumbers(m.trainingViews[0].pose).size() == 17)
        listing.notes.push_back(
            "Training-view pose files hold 17 numbers; the first is taken as "
            "an extra leading number and skipped (distributed spelling).");
    } catch (const Error&) {
      // Reported when that view is read; opening does not depend on it.
    }
    break;
  }

  std::map<fs::path, std::vector<WillowAnnotationFiles>> annotations;
  std::vector<SceneInfo> scenes;
  if (!roots.testSet.empty()) {
    if (roots.annotations.empty())
      listing.notes.push_back(
          "No annotations folder (annotations/ or willow_annotations/willow/):"
          " the test views have no ground truth.");
    std::vector<std::string> skipped;
    for (const auto& dir : sortedEntries(roots.testSet)) {
      if (!isDir(dir)) continue;
      const auto id = numberAfter(dir.filename().string(), "T_", true);
      if (!id) {
        skipped.push_back(dir.filename().string());
        continue;
      }
      scenes.push_back(listScene(dir, *id, roots.annotations, annotations, listing));
    }
    if (!skipped.empty())
      listing.notes.push_back("Skipped " + std::to_string(skipped.size()) + " folder(s) in " +
                              roots.testSet.string() + " not named T_NN_<name> (e.g. " +
                              skipped[0] + ").");
    std::stable_sort(scenes.begin(), scenes.end(),
                     [](const SceneInfo& a, const SceneInfo& b) { return a.id < b.id; });
  } else {
    listing.notes.push_back("No test_set folder: the dataset has models only.");
  }

  LabelSidecar sidecar = LabelSidecar::read(root);
  if (!sidecar.labels.empty() || sidecar.gravity)
    listing.notes.push_back(std::string("Visibility labels and gravity from ") +
                            LabelSidecar::kFileName + ".");
  const auto gravity = sidecar.gravity;
  auto imposters = sidecar.imposters;
  auto dataset = std::make_unique<Dataset>(
      root, std::make_unique<detail::WillowBackend>(std::move(annotations), std::move(sidecar)),
      std::move(models), std::move(scenes));
  dataset->notes = std::move(listing.notes);
  dataset->gravity = gravity;
  dataset->imposters = std::move(imposters);
  return dataset;
}

}  // namespace gts
