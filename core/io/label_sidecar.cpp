#include "gts/io/label_sidecar.h"

#include <cmath>

#include <nlohmann/json.hpp>

#include "file_exists.h"
#include "gts/common/error.h"
#include "gts/dataset/plausible.h"
#include "gts/io/atomic_file.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace gts {

namespace {

std::vector<double> numbers(const json& e, const char* key, std::size_t n, const fs::path& file) {
  const auto v = e.at(key).get<std::vector<double>>();
  if (v.size() != n)
    throw Error(
        file, "imposter \"" + std::string(key) + "\" must hold " + std::to_string(n) + " numbers");
  for (double x : v)
    if (!std::isfinite(x))
      throw Error(file, "imposter \"" + std::string(key) + "\" holds a non-finite number");
  return v;
}

// {"scene", "name", "model_to_scene" (4 x 4 row-major, metres), "bounds_min", "bounds_max"}.
ImposterPlacement imposterFromJson(const json& e, const fs::path& file) {
  ImposterPlacement p;
  p.sceneId = e.at("scene").get<int>();
  p.name = e.value("name", std::string());
  const auto m = numbers(e, "model_to_scene", 16, file);
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c)
      p.modelToScene.matrix()(r, c) = m[std::size_t(4 * r + c)];
  const std::string problem = problemWithPose(p.modelToScene);
  if (!problem.empty()) throw Error(file, "imposter \"model_to_scene\": " + problem);
  const auto lo = numbers(e, "bounds_min", 3, file), hi = numbers(e, "bounds_max", 3, file);
  p.bounds = Eigen::AlignedBox3d(Eigen::Vector3d(lo[0], lo[1], lo[2]),
                                 Eigen::Vector3d(hi[0], hi[1], hi[2]));
  if (p.bounds.isEmpty()) throw Error(file, "imposter bounds: a minimum above its maximum");
  return p;
}

json imposterJson(const ImposterPlacement& p) {
  std::vector<double> m;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c)
      m.push_back(p.modelToScene.matrix()(r, c));
  const Eigen::Vector3d& lo = p.bounds.min();
  const Eigen::Vector3d& hi = p.bounds.max();
  return {{"scene", p.sceneId},
          {"name", p.name},
          {"model_to_scene", m},
          {"bounds_min", {lo.x(), lo.y(), lo.z()}},
          {"bounds_max", {hi.x(), hi.y(), hi.z()}}};
}

}  // namespace

void LabelSidecar::record(int sceneId, int viewId, const GtInstance& inst) {
  labels[{sceneId, viewId, inst.objectId, inst.instanceIndex}] = {inst.label, inst.provenance};
}

void LabelSidecar::apply(int sceneId, int viewId, GtInstance& inst) const {
  auto it = labels.find({sceneId, viewId, inst.objectId, inst.instanceIndex});
  if (it == labels.end()) return;
  inst.label = it->second.label;
  inst.provenance = it->second.provenance;
}

LabelSidecar LabelSidecar::read(const fs::path& datasetRoot) {
  const fs::path file = datasetRoot / kFileName;
  LabelSidecar sidecar;
  if (!detail::fileExists(file)) return sidecar;
  try {
    const json j = json::parse(readTextFile(file));
    if (j.contains("generator")) sidecar.generator = j.at("generator").get<std::string>();
    if (j.contains("gravity")) {
      const auto g = j.at("gravity").get<std::vector<double>>();
      if (g.size() != 3) throw Error(file, "\"gravity\" must hold 3 numbers");
      sidecar.gravity = Eigen::Vector3d(g[0], g[1], g[2]);
      const std::string problem = problemWithDirection(*sidecar.gravity);
      if (!problem.empty()) throw Error(file, "\"gravity\": " + problem);
      sidecar.gravity->normalize();
    }
    for (const auto& e : j.value("imposters", json::array()))
      sidecar.imposters.push_back(imposterFromJson(e, file));
    for (const auto& e : j.value("labels", json::array())) {
      Entry entry{visibilityLabelFromString(e.at("label").get<std::string>()),
                  provenanceFromString(e.value("provenance", std::string("source")))};
      sidecar.labels[{e.at("scene").get<int>(), e.at("view").get<int>(), e.at("obj").get<int>(),
                      e.at("k").get<int>()}] = entry;
    }
  } catch (const json::exception& ex) {
    throw Error(file, std::string("invalid GT Studio sidecar: ") + ex.what());
  } catch (const Error& ex) {
    if (ex.file().empty()) throw Error(file, ex.what());
    throw;
  }
  return sidecar;
}

void LabelSidecar::write(const fs::path& datasetRoot) const {
  json j;
  j["format"] = "gtstudio-dataset-sidecar";
  j["version"] = 1;
  if (!generator.empty()) j["generator"] = generator;
  if (gravity) j["gravity"] = {gravity->x(), gravity->y(), gravity->z()};
  json list = json::array();
  for (const auto& [key, entry] : labels) {
    const auto& [scene, view, obj, k] = key;
    list.push_back({{"scene", scene},
                    {"view", view},
                    {"obj", obj},
                    {"k", k},
                    {"label", toString(entry.label)},
                    {"provenance", toString(entry.provenance)}});
  }
  j["labels"] = list;
  if (!imposters.empty()) {
    json placed = json::array();
    for (const ImposterPlacement& p : imposters)
      placed.push_back(imposterJson(p));
    j["imposters"] = placed;
  }
  writeTextAtomically(datasetRoot / kFileName, j.dump(1) + "\n");
}

}  // namespace gts
