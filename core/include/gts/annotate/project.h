#pragma once
// A GT Studio project file (*.gtsproj, JSON): which dataset it works on, which detection results
// are loaded, and where the user was. The source dataset is never written; everything a user
// changes lives in the project. Paths are stored relative to the project file when they can be,
// so a project and its dataset can move together.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace gts {

struct Project {
  static constexpr int kVersion = 1;
  std::filesystem::path dataset;                   // absolute once read
  std::vector<std::filesystem::path> resultFiles;  // BOP results CSV files, absolute once read
  std::optional<double> scoreThreshold;
  int sceneIndex = -1, viewIndex = -1;  // the view last shown
};

// Throws gts::Error naming the file: missing, not JSON, wrong format or version, wrong types.
Project readProject(const std::filesystem::path& file);
// Writes atomically (temporary file, then rename).
void writeProject(const std::filesystem::path& file, const Project& project);

}  // namespace gts
