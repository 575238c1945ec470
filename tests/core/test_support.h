#pragma once
// Helpers shared by the core tests: fresh temporary folders and the shared data paths.
#include <filesystem>
#include <string>

namespace gts::test {

// A new, empty folder under the build tree's test tmp dir, unique per call.
std::filesystem::path freshDir(const std::string& name);
// ../shared/data/<relative>
std::filesystem::path sharedData(const std::string& relative);

// The comma-decimal locale the tests read and write files under (QApplication adopts the user's
// locale; a German desktop is the common case that breaks "0.5"). Every core test binary runs a
// second time with GTS_TEST_LOCALE set to it (see tests/CMakeLists.txt): before any test, the C
// library's locale (what strtod and printf follow) and the global C++ locale (what streams
// follow) are both switched to it, and a test binary whose locale cannot be set fails.
constexpr const char* kCommaLocale = "de_DE.UTF-8";
// True when the process runs under a comma-decimal locale right now: printf("%g", 0.5) is "0,5".
bool commaDecimalLocaleActive();

}  // namespace gts::test
