// The dataset sidecar gtstudio_dataset.json (labels with provenance, gravity).
#include <filesystem>

#include "fuzz_support.h"
#include "gts/io/label_sidecar.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace gts;
  const auto root = fuzz::scratchDir() / "sidecar";
  std::filesystem::create_directories(root);
  const auto file = root / LabelSidecar::kFileName;
  fuzz::writeInput("sidecar_input", data, size);
  std::filesystem::rename(fuzz::scratchDir() / "sidecar_input", file);
  fuzz::refusedOnlyWithError([&] { LabelSidecar::read(root); });
  return 0;
}
