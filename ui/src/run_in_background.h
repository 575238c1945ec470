#pragma once
// Private to the main window's .cpp files: background work on Qt's thread pool whose outcome (a
// value or an error message) is delivered on the GUI thread.
#include <QFutureWatcher>
#include <QString>
#include <QtConcurrent/QtConcurrent>
#include <memory>

#include "gts/common/error.h"

namespace gts::ui {

template <typename T>
struct Outcome {
  std::shared_ptr<T> value;
  QString error;  // set when value is null
};

// Runs `work` (returning std::shared_ptr<T>) on the thread pool and calls `done` with its
// outcome on the thread of `owner`, which owns the watcher (so nothing is delivered after it is
// gone).
template <typename T, typename Work, typename Done>
void runInBackground(QObject* owner, Work work, Done done) {
  auto* watcher = new QFutureWatcher<Outcome<T>>(owner);
  QObject::connect(watcher, &QFutureWatcher<Outcome<T>>::finished, owner, [watcher, done] {
    const Outcome<T> result = watcher->result();
    watcher->deleteLater();
    done(result);
  });
  watcher->setFuture(QtConcurrent::run([work]() -> Outcome<T> {
    try {
      return {work(), {}};
    } catch (const Cancelled&) {
      return {nullptr, "cancelled"};
    } catch (const std::exception& e) {
      return {nullptr, QString::fromUtf8(e.what())};
    } catch (...) {
      // Whatever a library throws must end in a message, never in std::terminate.
      return {nullptr, QString("unexpected error (an exception of unknown type)")};
    }
  }));
}

}  // namespace gts::ui
