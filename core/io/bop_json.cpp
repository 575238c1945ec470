#include "bop_json.h"

#include <Eigen/SVD>
#include <cmath>
#include <locale>
#include <sstream>

#include "gts/common/error.h"
#include "gts/common/numbers.h"
#include "gts/dataset/plausible.h"
#include "gts/io/atomic_file.h"
#include "gts/io/bop_format.h"

namespace fs = std::filesystem;

namespace gts::bop {

namespace {
std::string prefix(const std::string& where) {
  return where.empty() ? "" : where + ": ";
}
}  // namespace

json readJsonFile(const fs::path& file) {
  const std::string text = readTextFile(file);
  try {
    return json::parse(text);
  } catch (const json::exception& ex) {
    // nlohmann rejects NaN and Infinity literals here, which is what Python's json writes for
    // a NaN pose; the message says so through "invalid literal".
    throw Error(file, std::string("invalid JSON: ") + ex.what());
  }
}

void requireObject(const json& j, const fs::path& file, const std::string& where) {
  if (!j.is_object())
    throw Error(file, prefix(where) + "expected a JSON object, found " + j.type_name());
}

int idFromKey(const std::string& key, const fs::path& file) {
  const std::optional<int> parsed = parseInt(key);
  const int id = parsed ? *parsed : -1;
  if (id < 0)
    throw Error(file, "key \"" + key + "\" is not an image id (expected a number such as \"0\")");
  return id;
}

const json& member(const json& obj, const char* key, const fs::path& file,
                   const std::string& where) {
  requireObject(obj, file, where);
  auto it = obj.find(key);
  if (it == obj.end()) throw Error(file, prefix(where) + "\"" + key + "\" is missing");
  return *it;
}

std::vector<double> numbers(const json& obj, const char* key, std::size_t n, const fs::path& file,
                            const std::string& where) {
  const json& a = member(obj, key, file, where);
  const std::string need =
      prefix(where) + "\"" + key + "\" must be an array of " + std::to_string(n) + " numbers";
  if (!a.is_array()) throw Error(file, need + ", found " + a.type_name());
  if (a.size() != n) throw Error(file, need + ", found " + std::to_string(a.size()) + " values");
  std::vector<double> v;
  v.reserve(n);
  for (const auto& x : a) {
    if (!x.is_number()) throw Error(file, need + ", found a " + std::string(x.type_name()));
    v.push_back(x.get<double>());
    if (!std::isfinite(v.back())) throw Error(file, need + ", found a non-finite value");
  }
  return v;
}

double number(const json& obj, const char* key, const fs::path& file, const std::string& where) {
  const json& x = member(obj, key, file, where);
  if (!x.is_number())
    throw Error(file, prefix(where) + "\"" + key + "\" must be a number, found " + x.type_name());
  const double v = x.get<double>();
  if (!std::isfinite(v)) throw Error(file, prefix(where) + "\"" + key + "\" is not finite");
  return v;
}

int integer(const json& obj, const char* key, const fs::path& file, const std::string& where) {
  const json& x = member(obj, key, file, where);
  // 3.0 is accepted: some scripts write every number as a float.
  const bool integral =
      x.is_number_integer() || (x.is_number_float() && std::isfinite(x.get<double>()) &&
                                x.get<double>() == std::floor(x.get<double>()));
  if (!integral || std::abs(x.get<double>()) > 2e9)
    throw Error(file, prefix(where) + "\"" + key + "\" must be an integer, found " +
                          (x.is_number() ? x.dump() : std::string(x.type_name())));
  return int(x.get<double>());
}

Eigen::Isometry3d pose(const json& obj, const char* rKey, const char* tKey, const fs::path& file,
                       const std::string& where) {
  const std::vector<double> r = numbers(obj, rKey, 9, file, where);
  const std::vector<double> t = numbers(obj, tKey, 3, file, where);
  Eigen::Isometry3d p = poseFromBop(r.data(), t.data());
  const Eigen::Matrix3d m = p.linear();
  const double err = (m.transpose() * m - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (err > 1e-3 || m.determinant() < 0)
    throw Error(file, prefix(where) + "\"" + rKey + "\" is not a rotation matrix");
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(m, Eigen::ComputeFullU | Eigen::ComputeFullV);
  p.linear() = svd.matrixU() * svd.matrixV().transpose();
  const std::string problem = problemWithPose(p);
  if (!problem.empty())
    throw Error(file, prefix(where) + "\"" + rKey + "\", \"" + tKey + "\": " + problem);
  return p;
}

json rotationJson(const Eigen::Isometry3d& pose) {
  double r[9], t[3];
  poseToBop(pose, r, t);
  return json(std::vector<double>(r, r + 9));
}

json translationMmJson(const Eigen::Isometry3d& pose) {
  double r[9], t[3];
  poseToBop(pose, r, t);
  return json(std::vector<double>(t, t + 3));
}

std::string dumpIndex(const std::map<int, json>& entries) {
  std::ostringstream out;
  out.imbue(std::locale::classic());  // no digit grouping, whatever the global locale
  out << "{";
  bool first = true;
  for (const auto& [id, value] : entries) {
    out << (first ? "\n  \"" : ",\n  \"") << id << "\": " << value.dump();
    first = false;
  }
  out << (first ? "}\n" : "\n}\n");
  return out.str();
}

}  // namespace gts::bop
