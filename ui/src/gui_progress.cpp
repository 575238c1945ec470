#include "gts/ui/gui_progress.h"

#include <QPointer>
#include <QTimer>

namespace gts::ui {

GuiProgress::GuiProgress(QProgressBar* bar, std::shared_ptr<CancelToken> token)
    : token_(std::move(token)), state_(std::make_shared<State>()) {
  // The timer belongs to the bar (GUI thread) and ends with it, or once the sink is gone.
  auto* timer = new QTimer(bar);
  QPointer<QProgressBar> guard(bar);
  QObject::connect(timer, &QTimer::timeout, timer,
                   [timer, guard, state = state_, shown = -1]() mutable {
                     int value = -1;
                     std::string stage;
                     bool done = false;
                     {
                       std::lock_guard<std::mutex> lock(state->mutex);
                       value = state->value;
                       stage = state->stage;
                       done = state->done;
                     }
                     if (guard && value >= 0 && value != shown) {
                       guard->setRange(0, 1000);
                       guard->setValue(value);
                       guard->setToolTip(QString::fromStdString(stage));
                       shown = value;
                     }
                     if (done) timer->deleteLater();
                   });
  timer->start(100);
}

GuiProgress::~GuiProgress() {
  std::lock_guard<std::mutex> lock(state_->mutex);
  state_->done = true;
}

void GuiProgress::report(double fraction, const std::string& stage) {
  std::lock_guard<std::mutex> lock(state_->mutex);
  state_->value = static_cast<int>(fraction * 1000);
  state_->stage = stage;
}

}  // namespace gts::ui
