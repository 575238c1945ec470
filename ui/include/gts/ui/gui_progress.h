#pragma once
// Progress of background work shown in the status bar, and Cancel. The worker thread reports
// through a ProgressSink into a small state under a mutex; a timer on the GUI thread shows the
// newest state ten times a second. So the worker never touches a widget or posts to one that may
// be gone, and every value crosses threads under a lock that ThreadSanitizer sees (Qt's own
// locks are invisible to it). Cancel sets a shared flag the worker polls.
#include <QProgressBar>
#include <QString>
#include <atomic>
#include <memory>
#include <mutex>
#include <string>

#include "gts/common/progress.h"

namespace gts::ui {

struct CancelToken {
  std::atomic<bool> cancelled{false};
};

class GuiProgress : public ProgressSink {
 public:
  // Call on the GUI thread; `bar` shows the progress until this sink is destroyed (on any
  // thread) or the bar is.
  GuiProgress(QProgressBar* bar, std::shared_ptr<CancelToken> token);
  ~GuiProgress() override;
  GuiProgress(const GuiProgress&) = delete;
  GuiProgress& operator=(const GuiProgress&) = delete;

  void report(double fraction, const std::string& stage) override;
  bool cancelled() const override { return token_->cancelled.load(); }

  // What the worker reported last; shared with the GUI thread's timer.
  struct State {
    std::mutex mutex;
    int value = -1;  // per mille, -1 = nothing reported yet
    std::string stage;
    bool done = false;  // the sink is gone: the timer stops
  };

 private:
  std::shared_ptr<CancelToken> token_;
  std::shared_ptr<State> state_;
};

}  // namespace gts::ui
