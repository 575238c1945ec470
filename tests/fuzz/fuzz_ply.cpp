// PLY meshes (ascii, binary little and big endian, any element and property layout).
#include "fuzz_support.h"
#include "gts/io/mesh_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto file = gts::fuzz::writeInput("input.ply", data, size);
  gts::fuzz::refusedOnlyWithError([&] { gts::readMesh(file, 1e-3); });
  return 0;
}
