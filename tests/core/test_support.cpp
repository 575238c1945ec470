#include "test_support.h"

#include <unistd.h>
#include <atomic>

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

}  // namespace gts::test
