#pragma once
// A small generated dataset shared by the detector's tests (made once per test binary: the
// generator's small preset with 4 objects and 1 scene), opened with the real reader.
#include <algorithm>
#include <chrono>
#include <memory>
#include <mutex>

#include "gts/common/progress.h"
#include "gts/dataset/dataset.h"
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

// The shared dataset's models with default training (trained once per test binary).
inline const detect::ModelSet& smallDetectModels() {
  static const detect::ModelSet m = [] {
    const auto d = openDataset(smallDetectDataset());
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
