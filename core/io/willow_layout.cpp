#include "willow_layout.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "gts/common/error.h"
#include "gts/common/numbers.h"
#include "gts/dataset/plausible.h"
#include "gts/io/atomic_file.h"

namespace fs = std::filesystem;

namespace gts::detail {
namespace {

bool isDir(const fs::path& p) {
  std::error_code ec;
  return fs::is_directory(p, ec);
}

bool endsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// Prefixes p of the folders "<p>_models" / "<p>_test_set" / "<p>_annotations" under root, e.g.
// "willow" and "challenge", sorted so that the choice does not depend on directory order.
std::vector<std::string> distributedPrefixes(const fs::path& root) {
  std::vector<std::string> prefixes;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(root, ec)) {
    if (!e.is_directory(ec)) continue;
    const std::string n = e.path().filename().string();
    for (const char* suffix : {"_models", "_test_set", "_annotations"})
      if (endsWith(n, suffix) && n.size() > std::strlen(suffix))
        prefixes.push_back(n.substr(0, n.size() - std::strlen(suffix)));
  }
  std::sort(prefixes.begin(), prefixes.end());
  prefixes.erase(std::unique(prefixes.begin(), prefixes.end()), prefixes.end());
  return prefixes;
}

}  // namespace

WillowRoots findWillowRoots(const fs::path& root) {
  WillowRoots r;
  if (isDir(root / "models")) r.models = root / "models";
  if (isDir(root / "test_set")) r.testSet = root / "test_set";
  if (isDir(root / "annotations")) r.annotations = root / "annotations";
  const auto prefixes = distributedPrefixes(root);
  for (const std::string& p : prefixes) {
    std::vector<std::string> used;
    if (r.models.empty() && isDir(root / (p + "_models"))) {
      r.models = root / (p + "_models");
      used.push_back(p + "_models/");
    }
    if (r.testSet.empty() && isDir(root / (p + "_test_set"))) {
      r.testSet = root / (p + "_test_set");
      used.push_back(p + "_test_set/");
    }
    // The distributed annotations sit one level down: willow_annotations/willow/T_01_.../
    if (r.annotations.empty() && isDir(root / (p + "_annotations") / p)) {
      r.annotations = root / (p + "_annotations") / p;
      used.push_back(p + "_annotations/" + p + "/");
    } else if (r.annotations.empty() && isDir(root / (p + "_annotations"))) {
      r.annotations = root / (p + "_annotations");
      used.push_back(p + "_annotations/");
    }
    if (!used.empty()) {
      std::string list;
      for (const auto& u : used)
        list += (list.empty() ? "" : ", ") + u;
      r.notes.push_back("Read the distributed TUW spelling of the dataset folders: " + list +
                        " (instead of models/, test_set/, annotations/).");
    }
  }
  if (prefixes.size() > 1)
    r.notes.push_back(
        "Several distributed TUW prefixes are present; used the first of each kind "
        "in alphabetical order.");
  return r;
}

std::string objectFolderName(int objectId) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "object_%02d", objectId);
  return buf;
}

std::string sceneFolderName(int sceneId, const std::string& name) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "T_%02d", sceneId);
  const std::string prefix = buf;
  // A scene read from a TUW dataset is named after its folder already.
  if (name == prefix || name.rfind(prefix + "_", 0) == 0) return name;
  std::string safe;
  for (char c : name)
    safe += (std::isalnum((unsigned char)c) || c == '-' || c == '.') ? c : '_';
  return safe.empty() ? prefix : prefix + "_" + safe;
}

std::string testCloudStem(int viewId) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "cloud_%010d", viewId);
  return buf;
}

std::string trainingStem(int index) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%04d", index);
  return buf;
}

std::optional<int> numberAfter(const std::string& name, const std::string& prefix, bool allowRest) {
  if (name.rfind(prefix, 0) != 0) return std::nullopt;
  std::size_t end = prefix.size();
  while (end < name.size() && std::isdigit((unsigned char)name[end]))
    ++end;
  if (end == prefix.size() || end - prefix.size() > 10) return std::nullopt;
  if (end != name.size() && !(allowRest && name[end] == '_')) return std::nullopt;
  return parseInt(std::string_view(name).substr(prefix.size(), end - prefix.size()));
}

std::vector<double> readNumbers(const fs::path& file) {
  const std::string text = readTextFile(file);
  std::vector<double> values;
  std::size_t i = 0;
  while (i < text.size()) {
    if (std::isspace((unsigned char)text[i]) || text[i] == ',') {
      ++i;
      continue;
    }
    std::size_t j = i;
    while (j < text.size() && !std::isspace((unsigned char)text[j]) && text[j] != ',')
      ++j;
    const std::string word = text.substr(i, j - i);
    const std::optional<double> parsed = parseDouble(word);
    if (!parsed)
      throw Error(file, "'" + word.substr(0, 30) + "' (value " + std::to_string(values.size() + 1) +
                            ") is not a number");
    const double v = *parsed;
    if (!std::isfinite(v))
      throw Error(file, "value " + std::to_string(values.size() + 1) + " is " + word +
                            "; poses and occlusions must be finite numbers");
    values.push_back(v);
    i = j;
  }
  return values;
}

Eigen::Isometry3d readPoseFile(const fs::path& file, bool leadingExtra, bool* hadExtra) {
  std::vector<double> v = readNumbers(file);
  const bool extra = leadingExtra && v.size() == 17;
  if (hadExtra) *hadExtra = extra;
  if (extra) v.erase(v.begin());
  if (v.size() != 16)
    throw Error(file, "holds " + std::to_string(v.size()) +
                          " numbers; a pose needs 16 (a row-major 4x4 matrix)" +
                          (leadingExtra ? " or 17 (with a leading extra number)" : ""));
  Eigen::Matrix4d m;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c)
      m(r, c) = v[4 * r + c];
  // Files hold single-precision rotations, so "rigid" is checked to a loose tolerance.
  const Eigen::Matrix3d rtr = m.topLeftCorner<3, 3>().transpose() * m.topLeftCorner<3, 3>();
  const double orthoError = (rtr - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (m.row(3).cwiseAbs().head<3>().maxCoeff() > 1e-6 || std::abs(m(3, 3) - 1) > 1e-6)
    throw Error(file, "the last row of the 4x4 matrix is not 0 0 0 1");
  if (orthoError > 1e-3 || m.topLeftCorner<3, 3>().determinant() < 0)
    throw Error(file, "the 3x3 part of the matrix is not a rotation (error " +
                          formatGeneral(orthoError, 3) + ")");
  Eigen::Isometry3d pose;
  pose.matrix() = m;
  const std::string problem = problemWithPose(pose);
  if (!problem.empty()) throw Error(file, problem);
  return pose;
}

std::string poseText(const Eigen::Isometry3d& pose) {
  std::string out;
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c)
      out += (c ? " " : "") + formatNumber(pose.matrix()(r, c));
    out += "\n";
  }
  return out;
}

}  // namespace gts::detail
