#include "test_support.h"

#include <gtest/gtest.h>
#include <unistd.h>
#include <atomic>
#include <clocale>
#include <cstdio>
#include <cstdlib>
#include <locale>
#include <mutex>
#include <stdexcept>
#include <vector>

namespace gts::test {

namespace {

// The folders this process made. CTest runs every test in its own process, and each folder's
// name holds the pid, so without removal a suite run leaves gigabytes behind, and they pile up
// run after run (a CI machine ran out of disk on them).
struct MadeFolders {
  std::mutex mutex;
  std::vector<std::filesystem::path> paths;
};
MadeFolders& madeFolders() {
  static MadeFolders folders;
  return folders;
}

}  // namespace

std::filesystem::path freshDir(const std::string& name) {
  static std::atomic<int> counter{0};
  // GTS_TEST_TMP in the environment overrides the build tree's folder (tests/tmp_cleanup.sh).
  const char* root = std::getenv("GTS_TEST_TMP");
  const auto dir = std::filesystem::path(root && *root ? root : GTS_TEST_TMP) /
                   (name + "_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  auto& made = madeFolders();
  const std::lock_guard<std::mutex> lock(made.mutex);
  made.paths.push_back(dir);
  return dir;
}

std::filesystem::path sharedData(const std::string& relative) {
  return std::filesystem::path(GTS_SHARED_DIR) / "data" / relative;
}

bool commaDecimalLocaleActive() {
  char buf[16];
  std::snprintf(buf, sizeof buf, "%g", 0.5);
  return std::string(buf) == "0,5";
}

namespace {

// Switches the whole process to GTS_TEST_LOCALE before the first test (see test_support.h).
class LocaleEnvironment : public ::testing::Environment {
 public:
  void SetUp() override {
    const char* name = std::getenv("GTS_TEST_LOCALE");
    if (!name || !*name) return;
    try {
      std::locale::global(std::locale(name));  // sets the C locale too, since it has a name
    } catch (const std::runtime_error&) {
      FAIL() << "locale " << name << " is not installed (packaging/install-deps.sh makes it)";
    }
    ASSERT_NE(std::setlocale(LC_ALL, name), nullptr) << name;
    ASSERT_TRUE(commaDecimalLocaleActive()) << name << " does not write 0.5 as 0,5";
  }
};

// Removes the folders freshDir made once every test of the process has passed; a failed run
// keeps them, to be looked at.
class FolderCleanup : public ::testing::Environment {
 public:
  void TearDown() override {
    if (!::testing::UnitTest::GetInstance()->Passed()) return;
    auto& made = madeFolders();
    const std::lock_guard<std::mutex> lock(made.mutex);
    for (const auto& dir : made.paths) {
      std::error_code ignored;  // a folder a test removed itself is fine
      std::filesystem::remove_all(dir, ignored);
    }
    made.paths.clear();
  }
};

[[maybe_unused]] const auto* const registered =
    ::testing::AddGlobalTestEnvironment(new LocaleEnvironment);
[[maybe_unused]] const auto* const cleanup = ::testing::AddGlobalTestEnvironment(new FolderCleanup);

}  // namespace

}  // namespace gts::test
