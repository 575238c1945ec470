#include "gts/io/label_sidecar.h"

#include <nlohmann/json.hpp>

#include "gts/common/error.h"
#include "gts/dataset/plausible.h"
#include "gts/io/atomic_file.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace gts {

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
  if (!fs::exists(file)) return sidecar;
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
  writeTextAtomically(datasetRoot / kFileName, j.dump(1) + "\n");
}

}  // namespace gts
