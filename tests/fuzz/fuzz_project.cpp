// GT Studio project files (*.gtsproj): paths, results, the view, corrections and change log.
#include "fuzz_support.h"
#include "gts/annotate/project.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto file = gts::fuzz::writeInput("input.gtsproj", data, size);
  gts::fuzz::refusedOnlyWithError([&] { gts::readProject(file); });
  return 0;
}
