#include "stderr_progress.h"

#include <unistd.h>

#include <csignal>
#include <cstdio>

namespace gts::cli {

namespace {
volatile std::sig_atomic_t g_interrupted = 0;
void onInterrupt(int) {
  g_interrupted = 1;
}
}  // namespace

StderrProgress::StderrProgress(bool quiet)
    : quiet_(quiet), tty_(::isatty(STDERR_FILENO) != 0), start_(std::chrono::steady_clock::now()) {
  last_ = start_;
  std::signal(SIGINT, onInterrupt);
  std::signal(SIGTERM, onInterrupt);
}

StderrProgress::~StderrProgress() {
  done();
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
}

void StderrProgress::report(double fraction, const std::string& stage) {
  if (quiet_) return;
  const auto now = std::chrono::steady_clock::now();
  const int percent = static_cast<int>(fraction * 100.0 + 0.5);
  // Work shorter than a second stays silent. Then a terminal gets an in-place line at most every
  // 0.25 s; a log gets a line every 10 % or every 5 s, whichever comes first.
  const double sinceStart = std::chrono::duration<double>(now - start_).count();
  const double sinceLast = std::chrono::duration<double>(now - last_).count();
  if (sinceStart < 1.0) return;
  if (percent == lastPercent_ && stage == lastStage_) return;
  if (tty_) {
    if (sinceLast < 0.25 && percent < 100) return;
  } else {
    const bool newDecade = lastPercent_ < 0 || percent / 10 != lastPercent_ / 10;
    if (!newDecade && sinceLast < 5.0) return;
  }
  last_ = now;
  lastPercent_ = percent;
  lastStage_ = stage;
  if (tty_) {
    std::fprintf(stderr, "\r\033[K[%3d%%] %s", percent, stage.c_str());
    drawn_ = true;
  } else {
    std::fprintf(stderr, "[%3d%%] %s\n", percent, stage.c_str());
  }
  std::fflush(stderr);
}

bool StderrProgress::cancelled() const {
  return g_interrupted != 0;
}

void StderrProgress::done() {
  if (drawn_) std::fprintf(stderr, "\n");
  drawn_ = false;
}

}  // namespace gts::cli
