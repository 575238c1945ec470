#pragma once
// Progress of background work shown in the status bar: the worker thread reports through a
// ProgressSink; updates reach the GUI thread as queued calls, and Cancel sets a shared flag the
// worker polls.
#include <QCoreApplication>
#include <QMetaObject>
#include <QPointer>
#include <QProgressBar>
#include <atomic>
#include <memory>

#include "gts/common/progress.h"

namespace gts::ui {

struct CancelToken {
  std::atomic<bool> cancelled{false};
};

class GuiProgress : public ProgressSink {
 public:
  GuiProgress(QProgressBar* bar, std::shared_ptr<CancelToken> token)
      : bar_(bar), token_(std::move(token)) {}
  void report(double fraction, const std::string& stage) override {
    const int value = static_cast<int>(fraction * 1000);
    if (value == last_) return;
    last_ = value;
    QPointer<QProgressBar> bar = bar_;
    const QString text = QString::fromStdString(stage);
    QMetaObject::invokeMethod(
        bar_,
        [bar, value, text] {
          if (!bar) return;
          bar->setRange(0, 1000);
          bar->setValue(value);
          bar->setToolTip(text);
        },
        Qt::QueuedConnection);
  }
  bool cancelled() const override { return token_->cancelled.load(); }

 private:
  QPointer<QProgressBar> bar_;
  std::shared_ptr<CancelToken> token_;
  int last_ = -1;
};

}  // namespace gts::ui
