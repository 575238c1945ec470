// BOP results files (scene_id,im_id,obj_id,score,R,t,time).
#include "fuzz_support.h"
#include "gts/io/bop_results.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto file = gts::fuzz::writeInput("results.csv", data, size);
  gts::fuzz::refusedOnlyWithError([&] { gts::readBopResults(file); });
  return 0;
}
