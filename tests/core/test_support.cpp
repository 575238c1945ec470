#include "test_support.h"

#include <gtest/gtest.h>
#include <unistd.h>
#include <atomic>
#include <clocale>
#include <cstdio>
#include <cstdlib>
#include <locale>
#include <stdexcept>

namespace gts::test {

std::filesystem::path freshDir(const std::string& name) {
  static std::atomic<int> counter{0};
  const auto dir = std::filesystem::path(GTS_TEST_TMP) /
                   (name + "_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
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

[[maybe_unused]] const auto* const registered =
    ::testing::AddGlobalTestEnvironment(new LocaleEnvironment);

}  // namespace

}  // namespace gts::test
