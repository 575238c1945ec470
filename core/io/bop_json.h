#pragma once
// Checked access to BOP's JSON files (private to core/io). Every problem becomes a gts::Error
// that names the file and the entry, e.g. "scene_gt.json: im_id 3, instance 1: "cam_t_m2c" must
// be an array of 3 numbers", because BOP files are often produced by hand-written scripts.
#include <Eigen/Geometry>
#include <cstddef>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace gts::bop {

using nlohmann::json;

// Parses a whole file; missing file or invalid JSON (including NaN literals) -> gts::Error.
json readJsonFile(const std::filesystem::path& file);
// The top-level object of a BOP index file: keys are ids ("0", "1", ...).
void requireObject(const json& j, const std::filesystem::path& file, const std::string& where);
// "12" -> 12; anything else -> gts::Error.
int idFromKey(const std::string& key, const std::filesystem::path& file);

// Member `key` of object `obj`, which must exist.
const json& member(const json& obj, const char* key, const std::filesystem::path& file,
                   const std::string& where);
// Exactly n finite numbers.
std::vector<double> numbers(const json& obj, const char* key, std::size_t n,
                            const std::filesystem::path& file, const std::string& where);
double number(const json& obj, const char* key, const std::filesystem::path& file,
              const std::string& where);
int integer(const json& obj, const char* key, const std::filesystem::path& file,
            const std::string& where);
// A rotation (9 numbers, row-major) and translation (3, mm) as a pose in metres. The rotation
// must be orthonormal to 1e-3 (BOP files round to ~8 digits) and is re-orthonormalized.
Eigen::Isometry3d pose(const json& obj, const char* rKey, const char* tKey,
                       const std::filesystem::path& file, const std::string& where);

// JSON arrays of a pose in BOP units (rotation row-major, translation mm).
json rotationJson(const Eigen::Isometry3d& pose);
json translationMmJson(const Eigen::Isometry3d& pose);

// A BOP index file ({"id": value, ...} in id order, one entry per line), as BOP's own files are.
std::string dumpIndex(const std::map<int, json>& entries);

}  // namespace gts::bop
