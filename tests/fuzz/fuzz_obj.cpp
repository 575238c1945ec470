// Wavefront OBJ meshes (with the MTL file they name, when the input's folder has it).
#include "fuzz_support.h"
#include "gts/io/mesh_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto file = gts::fuzz::writeInput("input.obj", data, size);
  gts::fuzz::refusedOnlyWithError([&] { gts::readMesh(file); });
  return 0;
}
