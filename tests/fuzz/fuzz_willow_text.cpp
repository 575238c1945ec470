// The text files of the TUW layout: pose files (16 numbers, or 17 with a leading extra one),
// occlusion files and training-view index files, and the numbers in annotation file names.
#include <string>

#include "fuzz_support.h"
#include "willow_layout.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace gts;
  const auto file = fuzz::writeInput("pose.txt", data, size);
  fuzz::refusedOnlyWithError([&] { detail::readPoseFile(file, false); });
  fuzz::refusedOnlyWithError([&] { detail::readPoseFile(file, true); });
  fuzz::refusedOnlyWithError([&] { detail::readNumbers(file); });
  // A file name: "cloud_" + digits + "_..." as the annotation listing parses it.
  const std::string name(reinterpret_cast<const char*>(data), std::min<std::size_t>(size, 64));
  (void)detail::numberAfter(name, "cloud_", true);
  (void)detail::numberAfter(name, "object_", false);
  return 0;
}
