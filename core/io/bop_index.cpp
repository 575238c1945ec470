#include "bop_index.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <optional>

#include "bop_json.h"
#include "file_exists.h"
#include "gts/common/error.h"
#include "gts/common/numbers.h"
#include "gts/io/bop_format.h"

namespace fs = std::filesystem;

namespace gts::bop {
namespace {

bool allDigits(const std::string& s) {
  return !s.empty() &&
         std::all_of(s.begin(), s.end(), [](unsigned char c) { return std::isdigit(c); });
}

}  // namespace

std::vector<std::pair<int, fs::path>> sceneFolders(const fs::path& folder) {
  std::vector<std::pair<int, fs::path>> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(folder, ec)) {
    const std::string name = e.path().filename().string();
    if (e.is_directory() && allDigits(name) && name.size() <= 9)
      out.emplace_back(*parseInt(name), e.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

fs::path findSplit(const fs::path& root, std::vector<std::string>& notes) {
  std::vector<fs::path> subfolders;
  for (const auto& e : fs::directory_iterator(root))
    if (e.is_directory()) subfolders.push_back(e.path());
  std::sort(subfolders.begin(), subfolders.end());
  auto withPrefix = [&](const std::string& prefix) -> std::optional<fs::path> {
    for (const auto& f : subfolders)
      if (f.filename().string().rfind(prefix, 0) == 0 && !sceneFolders(f).empty()) return f;
    return std::nullopt;
  };
  std::vector<std::string> others;
  for (const auto& f : subfolders) {
    const std::string n = f.filename().string();
    if ((n.rfind("test", 0) == 0 || n.rfind("val", 0) == 0 || n.rfind("train", 0) == 0) &&
        !sceneFolders(f).empty())
      others.push_back(n);
  }
  auto choose = [&](const fs::path& split, const std::string& why) {
    std::string note = "BOP: scenes read from " + why;
    std::vector<std::string> unused;
    for (const auto& o : others)
      if (o != split.filename().string()) unused.push_back(o);
    if (!unused.empty()) {
      note += "; other splits not read as test scenes:";
      for (const auto& u : unused)
        note += " " + u + "/";
    }
    notes.push_back(note);
    return split;
  };
  if (auto f = withPrefix("test")) return choose(*f, f->filename().string() + "/");
  if (auto f = withPrefix("val")) return choose(*f, f->filename().string() + "/");
  if (!sceneFolders(root).empty()) return choose(root, "the numbered folders of the root itself");
  if (auto f = withPrefix("train"))
    return choose(*f, f->filename().string() + "/ (no test or val split found)");
  return {};
}

// models_info's "symmetries_discrete" (4x4 row-major, translation in mm) and
// "symmetries_continuous" ({"axis": [3], "offset": [3] mm}).
void readSymmetries(const json& entry, const fs::path& file, const std::string& where,
                    ObjectModel& m) {
  if (entry.contains("symmetries_discrete")) {
    const json& list = entry["symmetries_discrete"];
    if (!list.is_array())
      throw Error(file, where + ": \"symmetries_discrete\" must be an array of 4x4 matrices");
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string at = where + ", symmetries_discrete " + std::to_string(i);
      const json& a = list[i];
      if (!a.is_array() || a.size() != 16)
        throw Error(file, at + ": must be an array of 16 numbers (a 4x4 matrix, row-major)");
      std::vector<double> v;
      for (const json& x : a) {
        if (!x.is_number() || !std::isfinite(x.get<double>()))
          throw Error(file, at + ": must hold 16 finite numbers");
        v.push_back(x.get<double>());
      }
      Eigen::Matrix4d t;
      for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c)
          t(r, c) = v[std::size_t(r * 4 + c)];
      const Eigen::Matrix3d rot = t.topLeftCorner<3, 3>();
      if ((rot * rot.transpose() - Eigen::Matrix3d::Identity()).norm() > 1e-3)
        throw Error(file, at + ": the rotation is not orthonormal");
      Eigen::Isometry3d s = Eigen::Isometry3d::Identity();
      s.linear() = rot;
      s.translation() = t.topRightCorner<3, 1>() * 1e-3;
      m.discreteSymmetries.push_back(s);
    }
  }
  if (entry.contains("symmetries_continuous")) {
    const json& list = entry["symmetries_continuous"];
    if (!list.is_array()) throw Error(file, where + ": \"symmetries_continuous\" must be an array");
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string at = where + ", symmetries_continuous " + std::to_string(i);
      requireObject(list[i], file, at);
      const std::vector<double> axis = numbers(list[i], "axis", 3, file, at);
      const std::vector<double> offset = numbers(list[i], "offset", 3, file, at);
      ContinuousSymmetry c;
      c.axis = Eigen::Vector3d(axis[0], axis[1], axis[2]);
      if (c.axis.norm() < 1e-9) throw Error(file, at + ": the axis is zero");
      c.axis.normalize();
      c.offset = Eigen::Vector3d(offset[0], offset[1], offset[2]) * 1e-3;
      m.continuousSymmetries.push_back(c);
    }
  }
}

std::vector<ObjectModel> readModels(const fs::path& root, std::vector<std::string>& notes) {
  const fs::path folder = root / "models";
  const fs::path infoFile = folder / "models_info.json";
  std::map<int, ObjectModel> models;
  auto meshOf = [&](int id) {
    const fs::path ply = folder / ("obj_" + id6(id) + ".ply");
    return detail::fileExists(ply) ? ply : fs::path();
  };
  if (detail::fileExists(infoFile)) {
    const json info = readJsonFile(infoFile);
    requireObject(info, infoFile, "");
    for (const auto& [key, entry] : info.items()) {
      ObjectModel m;
      m.id = idFromKey(key, infoFile);
      const std::string where = "obj_id " + key;
      requireObject(entry, infoFile, where);
      if (entry.contains("diameter"))
        m.diameter = number(entry, "diameter", infoFile, where) * 1e-3;
      readSymmetries(entry, infoFile, where, m);
      if (entry.contains("name")) {
        if (!entry["name"].is_string())
          throw Error(infoFile, where + ": \"name\" must be a string");
        m.name = entry["name"].get<std::string>();
      }
      m.meshFile = meshOf(m.id);
      if (m.meshFile.empty())
        notes.push_back("BOP: object " + std::to_string(m.id) + " has no models/obj_" + id6(m.id) +
                        ".ply");
      models[m.id] = m;
    }
  } else if (fs::is_directory(folder)) {
    for (const auto& e : fs::directory_iterator(folder)) {
      const std::string stem = e.path().stem().string();
      const std::optional<int> id = parseInt(stem.substr(4));
      if (e.path().extension() != ".ply" || stem.rfind("obj_", 0) != 0 ||
          !allDigits(stem.substr(4)) || !id)
        continue;
      ObjectModel m;
      m.id = *id;
      m.meshFile = e.path();
      models[m.id] = m;
    }
    notes.push_back("BOP: no models/models_info.json; object diameters are unknown");
  }
  std::vector<ObjectModel> out;
  for (auto& [id, m] : models) {
    if (m.name.empty()) m.name = defaultObjectName(id);
    out.push_back(m);
  }
  return out;
}

std::map<std::string, fs::path> imagesIn(const fs::path& folder) {
  std::map<std::string, fs::path> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(folder, ec)) {
    const std::string ext = e.path().extension().string();
    if (ext != ".png" && ext != ".jpg" && ext != ".jpeg" && ext != ".tif") continue;
    // PNG wins when a stem exists in two encodings: it is lossless.
    auto [it, added] = out.emplace(e.path().stem().string(), e.path());
    if (!added && ext == ".png") it->second = e.path();
  }
  return out;
}

}  // namespace gts::bop
