#pragma once
// Shared by the export tests: a generated source dataset, a document with a few corrections
// made through the History (so the change log has their reasons), and a fingerprint of a
// folder's files to prove the source is never written.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <sstream>
#include <string>

#include "gts/annotate/commands.h"
#include "gts/annotate/document.h"
#include "gts/annotate/history.h"
#include "gts/io/open_dataset.h"
#include "gts/synth/synthesize.h"
#include "test_support.h"

namespace gts::test {

// A dataset generated into a fresh folder and opened.
inline std::shared_ptr<const Dataset> generate(const SynthOptions& options,
                                               const std::string& name) {
  NullProgress quiet;
  const std::filesystem::path dir = freshDir(name);
  synthesizeDataset(options, dir, quiet);
  return std::shared_ptr<const Dataset>(openDataset(dir));
}

// A few objects, one scene of two views: enough for the folder handling tests, and quick.
inline SynthOptions tinyOptions() {
  SynthOptions o = SynthOptions::small();
  o.objects = 3;
  o.imposters = 0;
  o.scenes = 1;
  o.viewsPerScene = 2;
  o.minObjectsPerScene = 2;
  o.maxObjectsPerScene = 3;
  o.trainingViews = 1;
  return o;
}

// Every file under `root` with its size, modification time and content.
using Fingerprint = std::map<std::string, std::string>;
inline Fingerprint fingerprint(const std::filesystem::path& root) {
  Fingerprint out;
  for (const auto& e : std::filesystem::recursive_directory_iterator(root)) {
    if (!e.is_regular_file()) continue;
    std::ifstream in(e.path(), std::ios::binary);
    std::ostringstream content;
    content << in.rdbuf();
    out[std::filesystem::relative(e.path(), root).string()] =
        std::to_string(e.file_size()) + "/" +
        std::to_string(e.last_write_time().time_since_epoch().count()) + "/" +
        std::to_string(std::hash<std::string>()(content.str()));
  }
  return out;
}

// A sink that asks to stop once a stage containing `at` has been reported.
class CancelAt : public ProgressSink {
 public:
  explicit CancelAt(std::string at) : at_(std::move(at)) {}
  void report(double, const std::string& stage) override {
    if (stage.find(at_) != std::string::npos) stop_ = true;
  }
  bool cancelled() const override { return stop_; }

 private:
  std::string at_;
  bool stop_ = false;
};

}  // namespace gts::test
