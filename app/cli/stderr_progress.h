#pragma once
// Progress of long CLI work on stderr, and Ctrl-C as a cancel request.
#include <chrono>
#include <string>

#include "gts/common/progress.h"

namespace gts::cli {

class StderrProgress : public ProgressSink {
 public:
  explicit StderrProgress(bool quiet = false);
  ~StderrProgress() override;
  void report(double fraction, const std::string& stage) override;
  bool cancelled() const override;
  // Ends the progress line (when drawn in place on a terminal).
  void done();

 private:
  bool quiet_;
  bool tty_;
  bool drawn_ = false;
  int lastPercent_ = -1;
  std::string lastStage_;
  std::chrono::steady_clock::time_point start_, last_;
};

}  // namespace gts::cli
