#pragma once
// Private to the main window's .cpp files: background work on a thread pool (a lane of the job
// manager) whose outcome (a value or an error message) is delivered on the GUI thread.
//
// The work goes to the pool, and its outcome comes back through the event queue; both hand-overs
// are ordered by locks inside libQt5Core, which ThreadSanitizer cannot see (Qt is not built with
// it), so it would report every value crossing them as a race. Each hand-over therefore also
// passes one atomic of ours (handOver), and nothing crossing is built after it: the task is
// complete before it is handed to the pool, the outcome is stored before the worker posts the
// delivery, and the delivery object was made on the GUI thread. The tsan preset then checks our
// data across these threads; in production it costs one atomic operation per hand-over.
#include <QObject>
#include <QPointer>
#include <QRunnable>
#include <QString>
#include <QThreadPool>
#include <atomic>
#include <functional>
#include <memory>

#include "gts/common/error.h"
#include "gts/ui/job_manager.h"

namespace gts::ui {

template <typename T>
struct Outcome {
  std::shared_ptr<T> value;
  QString error;  // set when value is null
};

namespace detail {

// Orders what this thread did before with what the thread that calls it next does after.
inline void handOver() {
  static std::atomic<unsigned long> sequence{0};
  sequence.fetch_add(1, std::memory_order_acq_rel);
}

// Lives on the GUI thread; the worker posts deliver() to it by name, so that no object the GUI
// thread reads is made on the worker after its last hand-over. Deletes itself once delivered.
class Delivery : public QObject {
  Q_OBJECT
 public:
  explicit Delivery(std::function<void()> deliver) : deliver_(std::move(deliver)) {}
 public Q_SLOTS:
  void deliver();  // run_in_background.cpp

 private:
  std::function<void()> deliver_;
};

class Task : public QRunnable {
 public:
  explicit Task(std::function<void()> body) : body_(std::move(body)) {}
  void run() override {
    handOver();
    body_();
  }

 private:
  std::function<void()> body_;
};

}  // namespace detail

// Runs `work` (returning std::shared_ptr<T>) on `pool` and calls `done` with its outcome on the
// GUI thread, unless `owner` is gone by then.
template <typename T, typename Work, typename Done>
void runInBackground(QThreadPool* pool, QObject* owner, Work work, Done done) {
  auto outcome = std::make_shared<Outcome<T>>();
  QPointer<QObject> guard(owner);
  auto* delivery = new detail::Delivery([outcome, guard, done] {
    if (guard) done(*outcome);
  });
  auto* task = new detail::Task([outcome, work, delivery] {
    try {
      outcome->value = work();
    } catch (const Cancelled&) {
      outcome->error = "cancelled";
    } catch (const std::exception& e) {
      outcome->error = QString::fromUtf8(e.what());
    } catch (...) {
      // Whatever a library throws must end in a message, never in std::terminate.
      outcome->error = QString("unexpected error (an exception of unknown type)");
    }
    if (!outcome->value && outcome->error.isEmpty()) outcome->error = "no result";
    detail::handOver();
    QMetaObject::invokeMethod(delivery, "deliver", Qt::QueuedConnection);
  });
  detail::handOver();
  pool->start(task);
}

// Runs `work(Job&)` for a job the manager started, on the job's lane, and calls `done` with its
// outcome on the GUI thread, unless the job was superseded meanwhile (its result is dropped) or
// the owner is gone. The job ends Finished, Cancelled or Failed by its outcome, and its status
// bar row goes.
template <typename T, typename Work, typename Done>
void runJob(QObject* owner, JobManager* jobs, JobPtr job, Work work, Done done) {
  QPointer<JobManager> manager(jobs);
  runInBackground<T>(
      jobs->lane(job->kind()), owner, [job, work] { return work(*job); },
      [manager, job, done](const Outcome<T>& outcome) {
        if (!manager) return;
        const JobState state = outcome.value                           ? JobState::Finished
                               : outcome.error.startsWith("cancelled") ? JobState::Cancelled
                                                                       : JobState::Failed;
        if (manager->finish(job, state)) done(outcome);
      });
}

}  // namespace gts::ui
