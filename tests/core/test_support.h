#pragma once
// Helpers shared by the core tests: fresh temporary folders and the shared data paths.
#include <filesystem>
#include <string>

namespace gts::test {

// A new, empty folder under the build tree's test tmp dir, unique per call.
std::filesystem::path freshDir(const std::string& name);
// ../shared/data/<relative>
std::filesystem::path sharedData(const std::string& relative);

}  // namespace gts::test
