#pragma once
// A small generated dataset shared by the detector's tests (the generator's small preset with 4
// objects and 1 scene), opened with the real reader, and its models.
//
// CTest runs every test in a process of its own, and making the dataset and training its models
// took most of each detector test's time (10 of 17 s under ThreadSanitizer). So under CTest the
// fixture test detect_shared_data (tests/CMakeLists.txt) makes them once, in $GTS_DETECT_SHARED,
// and the other processes read them there; a test binary run by hand makes its own, once.
#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <mutex>

#include "gts/common/progress.h"
#include "gts/dataset/dataset.h"
#include "gts/detect/models.h"
#include "gts/detect/training.h"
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

// $GTS_DETECT_SHARED/<part> when the fixture wrote it completely (`marker` is the file written
// last), else empty.
inline std::filesystem::path sharedDetectPart(const char* part, const char* marker) {
  const char* root = std::getenv("GTS_DETECT_SHARED");
  if (!root || !*root) return {};
  const auto dir = std::filesystem::path(root) / part;
  return std::filesystem::exists(dir / marker) ? dir : std::filesystem::path();
}

// The folder of the shared small dataset (the fixture's, or generated on first use).
inline const std::filesystem::path& smallDetectDataset() {
  static const std::filesystem::path dir = [] {
    if (auto shared = sharedDetectPart("dataset", "gtstudio_dataset.json"); !shared.empty())
      return shared;
    const auto d = freshDir("detect_small");
    NullProgress progress;
    synthesizeDataset(smallDetectOptions(), d, progress);
    return d;
  }();
  return dir;
}

// The shared dataset's models with default training (the fixture's, read back and checked
// current for the dataset, or trained on first use).
inline const detect::ModelSet& smallDetectModels() {
  static const detect::ModelSet m = [] {
    const auto d = openDataset(smallDetectDataset());
    if (auto shared = sharedDetectPart("models", "models.json"); !shared.empty()) {
      detect::ModelSet set = detect::readModelSet(shared);
      detect::requireCurrent(set, *d, shared);
      return set;
    }
    NullProgress progress;
    return detect::trainModels(*d, {}, progress).models;
  }();
  return m;
}

// Asks to stop after `after` checks, and keeps the longest time between two checks: how long a
// Cancel could wait.
class CountingCancel : public ProgressSink {
 public:
  explicit CountingCancel(int after = -1) : after_(after) {}
  void report(double, const std::string&) override {}
  bool cancelled() const override {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto now = std::chrono::steady_clock::now();
    longest_ = std::max(longest_, std::chrono::duration<double>(now - last_).count());
    last_ = now;
    ++checks_;
    return after_ >= 0 && checks_ > after_;
  }
  double longestGap() const { return longest_; }
  int checks() const { return checks_; }

 private:
  int after_;
  mutable std::mutex mutex_;
  mutable int checks_ = 0;
  mutable std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
  mutable double longest_ = 0;
};

}  // namespace gts::test
