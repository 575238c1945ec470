#pragma once
// A small generated dataset shared by the detector's tests (made once per test binary: the
// generator's small preset with 4 objects and 1 scene), opened with the real reader.
#include <memory>

#include "gts/common/progress.h"
#include "gts/dataset/dataset.h"
#include "gts/io/open_dataset.h"
#include "gts/synth/synthesize.h"
#include "test_support.h"

namespace gts::test {

inline SynthOptions smallDetectOptions() {
  SynthOptions o = SynthOptions::small();
  o.objects = 4;
  o.imposters = 1;
  o.scenes = 1;
  o.viewsPerScene = 2;
  return o;
}

// The folder of the shared small dataset (generated on first use).
inline const std::filesystem::path& smallDetectDataset() {
  static const std::filesystem::path dir = [] {
    const auto d = freshDir("detect_small");
    NullProgress progress;
    synthesizeDataset(smallDetectOptions(), d, progress);
    return d;
  }();
  return dir;
}

}  // namespace gts::test
