#pragma once
// Progress and cancellation for long core work. The GUI shows it as a progress bar with Cancel,
// the CLI as lines on stderr. Core functions call report() now and then and check cancelled();
// throwIfCancelled() turns a request to stop into gts::Cancelled. Parallel work calls report()
// from one thread at a time (under its own lock) but may ask cancelled() from several at once.
#include <atomic>
#include <string>

#include "gts/common/error.h"

namespace gts {

class ProgressSink {
 public:
  virtual ~ProgressSink() = default;
  // fraction in [0, 1] of the whole operation; stage says what is being done now.
  virtual void report(double fraction, const std::string& stage) = 0;
  virtual bool cancelled() const { return false; }

  void throwIfCancelled() const {
    if (cancelled()) throw Cancelled();
  }
};

// A sink that ignores reports and never cancels, for callers that do not care.
class NullProgress : public ProgressSink {
 public:
  void report(double, const std::string&) override {}
};

// Maps [0, 1] of a sub-task onto [begin, end] of a parent sink, so nested work reports
// one monotone fraction.
class SubProgress : public ProgressSink {
 public:
  SubProgress(ProgressSink& parent, double begin, double end)
      : parent_(parent), begin_(begin), end_(end) {}
  void report(double fraction, const std::string& stage) override {
    parent_.report(begin_ + (end_ - begin_) * fraction, stage);
  }
  bool cancelled() const override { return parent_.cancelled(); }

 private:
  ProgressSink& parent_;
  double begin_, end_;
};

// A sink whose cancel flag can be set from another thread.
class CancelFlag {
 public:
  void cancel() { flag_.store(true); }
  bool isSet() const { return flag_.load(); }

 private:
  std::atomic<bool> flag_{false};
};

}  // namespace gts
