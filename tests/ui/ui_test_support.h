#pragma once
// Shared by the GUI tests and benchmarks: the generated dataset they open. Each binary names its
// own folder, so tests that CTest runs in parallel never generate into the same one.
#include <QString>
#include <filesystem>

#include "gts/common/progress.h"
#include "gts/synth/synthesize.h"

namespace gts::uitest {

// GTS_TEST_TMP/<name>, generated with `options` on first use (a complete dataset has its
// sidecar, which the writer writes last).
inline QString syntheticDataset(const char* name, gts::SynthOptions options) {
  const std::filesystem::path dir = std::filesystem::path(GTS_TEST_TMP) / name;
  if (!std::filesystem::exists(dir / "gtstudio_dataset.json")) {
    std::filesystem::create_directories(GTS_TEST_TMP);
    gts::NullProgress quiet;
    options.force = true;
    gts::synthesizeDataset(options, dir, quiet);
  }
  return QString::fromStdString(dir.string());
}

}  // namespace gts::uitest
