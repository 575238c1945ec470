#pragma once
// A GT Studio project file (*.gtsproj, JSON): which dataset it works on, which detection results
// are loaded, and where the user was. The source dataset is never written; everything a user
// changes lives in the project. Paths are stored relative to the project file when they can be,
// so a project and its dataset can move together.
//
// Version 2 adds "corrections": the user's edits of the ground truth and their change log (see
// corrections.h; AnnotationDocument::fromProject / storeIn). Version 1 files read as projects
// without corrections. "models" (optional, any version) names the detector's models folder;
// "attached_models" (optional) the folder of meshes attached to a dataset without models of its
// own (a folder of PCD clouds: File -> Attach models).
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "gts/annotate/corrections.h"

namespace gts {

struct Project {
  static constexpr int kVersion = 2;
  std::filesystem::path dataset;                   // absolute once read
  std::vector<std::filesystem::path> resultFiles;  // BOP results CSV files, absolute once read
  std::optional<double> scoreThreshold;
  std::filesystem::path modelsFolder;    // the detector's models chosen; empty: the default cache
  std::filesystem::path attachedModels;  // meshes attached to the dataset; empty: none
  int sceneIndex = -1, viewIndex = -1;   // the view last shown
  Corrections corrections;               // the edited ground truth, over the dataset's
};

// Throws gts::Error naming the file: missing, not JSON, wrong format or version, wrong types,
// corrections that are malformed (which entry, and what is wrong with it).
Project readProject(const std::filesystem::path& file);
// Writes atomically (temporary file, then rename).
void writeProject(const std::filesystem::path& file, const Project& project);

// A fingerprint of `corrections` (edits, rejections and change log, as a project stores them):
// 16 hex digits, equal for equal corrections. Shards of one export must share it.
std::string correctionsFingerprint(const Corrections& corrections);

}  // namespace gts
