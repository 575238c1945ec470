// PCD files, header and body, in all three encodings (ascii, binary, binary_compressed): the
// organized-cloud reader, the point reader, the header reader and the integer-field reader, and
// the intrinsics recovered from what they return.
#include "fuzz_support.h"
#include "gts/io/pcd_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace gts;
  const auto file = fuzz::writeInput("input.pcd", data, size);
  fuzz::refusedOnlyWithError([&] {
    const OrganizedCloud c = readOrganizedPcd(file);
    fuzz::refusedOnlyWithError([&] { intrinsicsFromCloud(c.xyz, file); });
  });
  fuzz::refusedOnlyWithError([&] { readPcdPoints(file); });
  fuzz::refusedOnlyWithError([&] { readPcdHeader(file); });
  fuzz::refusedOnlyWithError([&] { readPcdIntField(file, "idx"); });
  return 0;
}
