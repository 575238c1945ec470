// A folder of organized PCD files read as one scene without ground truth, each file a view in
// name order. Opening reads only the PCD headers (to skip unorganized clouds, which cannot be a
// view); the camera of each view is fitted to its cloud when the view is loaded.
#include <algorithm>
#include <cctype>

#include "gts/common/error.h"
#include "gts/io/mesh_io.h"
#include "gts/io/open_dataset.h"
#include "gts/io/pcd_io.h"

namespace fs = std::filesystem;

namespace gts {
namespace {

class PcdFolderBackend : public DatasetBackend {
 public:
  std::string formatName() const override { return "pcd"; }

  View loadView(const SceneInfo& scene, const ViewInfo& info) const override {
    View view;
    view.sceneId = scene.id;
    view.viewId = info.id;
    OrganizedCloud cloud = readOrganizedPcd(info.cloud);
    view.intrinsics = intrinsicsFromCloud(cloud.xyz, info.cloud);
    view.depth = depthFromCloud(cloud.xyz);
    view.cloud = std::move(cloud.xyz);
    view.color = std::move(cloud.color);
    return view;
  }

  std::vector<GtInstance> loadInstances(const SceneInfo&, const ViewInfo&) const override {
    return {};
  }

  Mesh loadMesh(const ObjectModel& model) const override {
    // Only models attached from a folder of meshes (openDatasetWithModels) have a file.
    if (!model.meshFile.empty()) return readMesh(model.meshFile);
    throw Error("object " + std::to_string(model.id) +
                ": a PCD folder has no object models or meshes (File -> Attach models gives it "
                "some)");
  }
};

// Every mesh of `folder` as an object: ids 1, 2, ... in file-name order, each read once here so
// that a bad file is named now rather than when the object is first drawn.
std::vector<ObjectModel> modelsOf(const fs::path& folder) {
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) throw Error(folder, "models folder does not exist");
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(folder, ec)) {
    std::string ext = e.path().extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return char(std::tolower(c)); });
    if (e.is_regular_file(ec) && (ext == ".ply" || ext == ".obj")) files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  if (files.empty()) throw Error(folder, "holds no mesh (.ply or .obj) to attach as models");
  std::vector<ObjectModel> models;
  for (const fs::path& f : files) {
    const Mesh mesh = readMesh(f);  // throws gts::Error naming the file
    if (mesh.empty()) throw Error(f, "mesh has no triangles");
    ObjectModel m;
    m.id = int(models.size()) + 1;
    m.name = f.stem().string();
    m.meshFile = f;
    m.diameter = mesh.diameter();
    models.push_back(std::move(m));
  }
  return models;
}

}  // namespace

std::unique_ptr<Dataset> openDatasetWithModels(const fs::path& root, const fs::path& modelsFolder) {
  std::string why;
  const auto format = detectDatasetFormat(root, &why);
  if (format && *format != DatasetFormat::PcdFolder)
    throw Error(root, std::string("is a ") + toString(*format) +
                          " dataset, which has models of its own: only a folder of PCD clouds "
                          "takes attached models");
  std::vector<ObjectModel> models = modelsOf(modelsFolder);
  const std::unique_ptr<Dataset> plain = openPcdFolder(root);
  auto dataset = std::make_unique<Dataset>(root, std::make_unique<PcdFolderBackend>(),
                                           std::move(models), plain->scenes());
  dataset->notes = plain->notes;
  dataset->notes.push_back("Models attached from " + modelsFolder.string() + ": " +
                           std::to_string(dataset->models().size()) + " mesh(es), objects 1.." +
                           std::to_string(dataset->models().size()) + " in file-name order.");
  return dataset;
}

std::unique_ptr<Dataset> openPcdFolder(const fs::path& root) {
  std::error_code ec;
  if (!fs::is_directory(root, ec)) throw Error(root, "folder does not exist");
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(root, ec))
    if (e.is_regular_file(ec) && e.path().extension() == ".pcd") files.push_back(e.path());
  std::sort(files.begin(), files.end());

  std::vector<std::string> notes;
  SceneInfo scene;
  scene.id = 0;
  scene.name =
      root.filename().empty() ? root.parent_path().filename().string() : root.filename().string();
  scene.folder = root;
  for (const fs::path& f : files) {
    PcdHeader header;
    try {
      header = readPcdHeader(f);
    } catch (const Error& e) {
      notes.push_back(std::string("Skipped ") + e.what());
      continue;
    }
    if (!header.organized()) {
      notes.push_back("Skipped " + f.filename().string() + ": not an organized cloud (" +
                      std::to_string(header.width) + " x " + std::to_string(header.height) +
                      " points), so it has no image and no camera to recover.");
      continue;
    }
    if (!header.has("x") || !header.has("y") || !header.has("z")) {
      notes.push_back("Skipped " + f.filename().string() + ": no x/y/z fields.");
      continue;
    }
    ViewInfo v;
    v.id = int(scene.views.size());
    v.cloud = f;
    scene.views.push_back(v);
  }
  if (scene.views.empty())
    throw Error(root, "no organized PCD file in the folder" +
                          (notes.empty() ? std::string() : " (" + notes.front() + ")"));
  notes.push_back("PCD folder: one scene of " + std::to_string(scene.views.size()) +
                  " view(s) in file-name order, no ground truth; intrinsics are fitted to each "
                  "cloud.");
  auto dataset = std::make_unique<Dataset>(root, std::make_unique<PcdFolderBackend>(),
                                           std::vector<ObjectModel>{},
                                           std::vector<SceneInfo>{std::move(scene)});
  dataset->notes = std::move(notes);
  return dataset;
}

}  // namespace gts
