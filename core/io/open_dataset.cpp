// Layout detection: each format is recognised by the folders and index files its distributed
// copies have, checked from the most specific (TUW folder names) to the least (any PCD file).
#include "gts/io/open_dataset.h"

#include <algorithm>
#include <cctype>

#include "gts/common/error.h"

namespace fs = std::filesystem;

namespace gts {
namespace {

const char* kLookedFor =
    "Willow/TUW (models/ with test_set/, willow_models/ + willow_test_set/, challenge_* "
    "folders, annotations/, or models/object_NN/); BOP (models/models_info.json, or test*/ or "
    "val*/ holding NNNNNN/scene_gt.json or NNNNNN/scene_camera.json); PCD folder (*.pcd files "
    "directly inside)";

bool isDir(const fs::path& p) {
  std::error_code ec;
  return fs::is_directory(p, ec);
}

bool isFile(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec);
}

std::vector<fs::path> entries(const fs::path& folder) {
  std::vector<fs::path> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(folder, ec))
    out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

bool startsWith(const std::string& s, const std::string& prefix) {
  return s.rfind(prefix, 0) == 0;
}

bool isBopSceneFolder(const fs::path& p) {
  const std::string n = p.filename().string();
  return isDir(p) && !n.empty() &&
         std::all_of(n.begin(), n.end(), [](unsigned char c) { return std::isdigit(c); }) &&
         (isFile(p / "scene_gt.json") || isFile(p / "scene_camera.json"));
}

// What marks the folder as Willow/TUW, or empty.
std::string willowMarker(const fs::path& root) {
  if (isDir(root / "models") && isDir(root / "test_set")) return "models/ and test_set/";
  if (isDir(root / "willow_models") || isDir(root / "willow_test_set")) return "willow_* folders";
  if (isDir(root / "annotations") || isDir(root / "willow_annotations"))
    return "an annotations folder";
  for (const auto& e : entries(root))
    if (isDir(e) && startsWith(e.filename().string(), "challenge_")) return "challenge_* folders";
  if (isDir(root / "test_set")) return "test_set/";
  for (const auto& e : entries(root / "models"))
    if (isDir(e) && startsWith(e.filename().string(), "object_")) return "models/object_NN/";
  return {};
}

std::string bopMarker(const fs::path& root) {
  if (isFile(root / "models" / "models_info.json")) return "models/models_info.json";
  for (const auto& split : entries(root)) {
    const std::string n = split.filename().string();
    if (!isDir(split) || !(startsWith(n, "test") || startsWith(n, "val"))) continue;
    for (const auto& scene : entries(split))
      if (isBopSceneFolder(scene)) return n + "/" + scene.filename().string() + "/";
  }
  for (const auto& scene : entries(root))
    if (isBopSceneFolder(scene)) return "scene folder " + scene.filename().string() + "/";
  return {};
}

std::string pcdMarker(const fs::path& root) {
  for (const auto& e : entries(root))
    if (isFile(e) && e.extension() == ".pcd") return "PCD files such as " + e.filename().string();
  return {};
}

}  // namespace

std::optional<DatasetFormat> detectDatasetFormat(const fs::path& root, std::string* why) {
  std::error_code ec;
  if (!fs::exists(root, ec)) throw Error(root, "folder does not exist");
  if (!fs::is_directory(root, ec)) throw Error(root, "is not a folder");
  auto found = [&](DatasetFormat f, const std::string& marker) {
    if (why) *why = std::string(toString(f)) + " layout: found " + marker;
    return std::optional<DatasetFormat>(f);
  };
  if (auto m = willowMarker(root); !m.empty()) return found(DatasetFormat::Willow, m);
  if (auto m = bopMarker(root); !m.empty()) return found(DatasetFormat::Bop, m);
  if (auto m = pcdMarker(root); !m.empty()) return found(DatasetFormat::PcdFolder, m);
  if (why) *why = std::string("looked for ") + kLookedFor;
  return std::nullopt;
}

std::unique_ptr<Dataset> openDataset(const fs::path& root) {
  std::string why;
  const auto format = detectDatasetFormat(root, &why);
  if (!format) throw Error(root, "not a dataset folder of a known layout; " + why);
  switch (*format) {
    case DatasetFormat::Willow:
      return openWillowDataset(root);
    case DatasetFormat::Bop:
      return openBopDataset(root);
    case DatasetFormat::PcdFolder:
      return openPcdFolder(root);
  }
  throw Error(root, "unhandled dataset format");
}

}  // namespace gts
