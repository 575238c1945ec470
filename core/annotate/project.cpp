#include "gts/annotate/project.h"

#include <cstdint>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "corrections_json.h"

#include "gts/common/error.h"
#include "gts/io/atomic_file.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace gts {

namespace {
// Relative to the project's folder where that is possible (same drive, no escaping needed).
std::string storedPath(const fs::path& p, const fs::path& base) {
  if (p.empty()) return {};
  std::error_code ec;
  const fs::path rel = fs::relative(fs::absolute(p), fs::absolute(base), ec);
  return (ec || rel.empty()) ? fs::absolute(p).string() : rel.string();
}

fs::path resolvedPath(const std::string& s, const fs::path& base) {
  const fs::path p(s);
  return p.is_absolute() ? p : (base / p).lexically_normal();
}
}  // namespace

Project readProject(const fs::path& file) {
  const fs::path base = fs::absolute(file).parent_path();
  Project p;
  try {
    const json j = json::parse(readTextFile(file));
    if (j.value("format", std::string()) != "gtstudio-project")
      throw Error(file, "not a GT Studio project (\"format\" is not \"gtstudio-project\")");
    const int version = j.at("version").get<int>();
    if (version < 1 || version > Project::kVersion)
      throw Error(file, "project version " + std::to_string(version) +
                            " is not supported (this GT Studio reads up to " +
                            std::to_string(Project::kVersion) + ")");
    p.dataset = resolvedPath(j.at("dataset").get<std::string>(), base);
    for (const auto& r : j.value("results", json::array()))
      p.resultFiles.push_back(resolvedPath(r.get<std::string>(), base));
    if (j.contains("score_threshold") && !j.at("score_threshold").is_null())
      p.scoreThreshold = j.at("score_threshold").get<double>();
    if (j.contains("models") && !j.at("models").is_null())
      p.modelsFolder = resolvedPath(j.at("models").get<std::string>(), base);
    if (j.contains("attached_models") && !j.at("attached_models").is_null())
      p.attachedModels = resolvedPath(j.at("attached_models").get<std::string>(), base);
    if (j.contains("view")) {
      p.sceneIndex = j.at("view").at("scene_index").get<int>();
      p.viewIndex = j.at("view").at("view_index").get<int>();
    }
    if (version >= 2 && j.contains("corrections"))
      p.corrections = detail::correctionsFromJson(j.at("corrections"), file);
  } catch (const json::exception& e) {
    throw Error(file, std::string("invalid project file: ") + e.what());
  }
  if (p.dataset.empty()) throw Error(file, "the project names no dataset");
  return p;
}

void writeProject(const fs::path& file, const Project& project) {
  const fs::path base = fs::absolute(file).parent_path();
  json j;
  j["format"] = "gtstudio-project";
  j["version"] = Project::kVersion;
  j["dataset"] = storedPath(project.dataset, base);
  json results = json::array();
  for (const auto& r : project.resultFiles)
    results.push_back(storedPath(r, base));
  j["results"] = results;
  j["score_threshold"] = project.scoreThreshold ? json(*project.scoreThreshold) : json(nullptr);
  if (!project.modelsFolder.empty()) j["models"] = storedPath(project.modelsFolder, base);
  if (!project.attachedModels.empty())
    j["attached_models"] = storedPath(project.attachedModels, base);
  if (project.sceneIndex >= 0)
    j["view"] = {{"scene_index", project.sceneIndex}, {"view_index", project.viewIndex}};
  j["corrections"] = detail::correctionsToJson(project.corrections);
  writeTextAtomically(file, j.dump(2) + "\n");
}

std::string correctionsFingerprint(const Corrections& corrections) {
  // FNV-1a over the stored form: stable across runs and machines, unlike std::hash.
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : detail::correctionsToJson(corrections).dump()) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(h));
  return text;
}

}  // namespace gts
