#pragma once
// GT Studio's sidecar `gtstudio_dataset.json` at a dataset's root. It carries what the standard
// layouts have no place for (visibility labels with provenance, the gravity vector, the
// generator's settings and imposters), so a dataset round-trips between formats without losing
// them. Readers use it when present and ignore its absence.
#include <Eigen/Core>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include "gts/dataset/types.h"

namespace gts {

struct LabelSidecar {
  static constexpr const char* kFileName = "gtstudio_dataset.json";

  struct Entry {
    VisibilityLabel label = VisibilityLabel::Unknown;
    Provenance provenance = Provenance::Source;
  };
  // (scene id, view id, object id, instance index) -> label
  std::map<std::tuple<int, int, int, int>, Entry> labels;
  std::optional<Eigen::Vector3d> gravity;
  std::vector<ImposterPlacement> imposters;
  std::string generator;  // free text, e.g. the synth settings

  void record(int sceneId, int viewId, const GtInstance& inst);
  // Sets label and provenance of `inst` when the sidecar has them.
  void apply(int sceneId, int viewId, GtInstance& inst) const;

  // Missing file -> empty sidecar; bad JSON -> gts::Error naming the file.
  static LabelSidecar read(const std::filesystem::path& datasetRoot);
  void write(const std::filesystem::path& datasetRoot) const;  // atomic
};

}  // namespace gts
