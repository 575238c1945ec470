#pragma once
// Every background job of the window (opening a dataset, loading a view, importing results,
// exporting, whole-dataset labels, scoring, snapping, training, detecting, evaluating, saving
// results) is a Job with its own name, progress, cancel and state, started through one
// JobManager. The manager holds the rules of which jobs run together: a new job may supersede
// older ones (cancelled at once; whatever they deliver later is dropped) or be refused while a
// conflicting one runs. The status bar shows one row per active job (JobsBar).
//
// Rules (JobManager::meet):
// - opening a dataset supersedes everything that works on the open one (view loads, prefetch,
//   import, labels, scoring, snap) and an older open, but not an export or a save of results:
//   they write a snapshot taken when they started, and an export is the user's to cancel;
// - saving results is refused while another save runs (both would write the same kind of
//   file, perhaps the same one);
// - a view load, an import, a prefetch or a scoring run supersedes an older one of its kind;
// - an export is refused while another export or the whole-dataset labels run (it would write
//   the labels as they were before those land), and the labels are refused during an export;
// - a snap is refused while another snap runs;
// - training and detection are refused while either runs (a detection needs the models that a
//   training is replacing; two detections would both replace the same views' results); a
//   dataset open supersedes both;
// - the review survey (measuring views never shown, for the Dataset dock's Review column)
//   supersedes an older survey and runs alongside everything else; its owner starts it only
//   while no other job is active (ReviewSurvey).
//
// Lanes: the work of a job runs on one of the manager's thread pools. Long jobs (export,
// whole-dataset labels, training, detection, evaluation, saving results) hold a thread each for as
// long as they run; with one pool of one thread per core, two of them left every view load waiting
// until one ended. The jobs a user waits for at once (open, view load, prefetch, import, scoring,
// snap) therefore have a lane of their own that long jobs never fill. The survey has a third lane,
// one thread at a lower CPU priority (nice 10): it uses time that nothing else wants, and no other
// job runs on that thread (a thread's priority, once lowered, cannot be raised again without
// privileges).
#include <QElapsedTimer>
#include <QObject>
#include <QString>
#include <QThreadPool>
#include <atomic>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "gts/common/progress.h"

namespace gts::ui {

enum class JobKind {
  Open,
  ViewLoad,
  Prefetch,
  Import,
  Export,
  AutoLabel,
  Score,
  Snap,
  Train,
  Detect,
  Evaluate,
  Survey,
  SaveResults
};
enum class JobState { Running, Finished, Failed, Cancelled, Superseded };

// A job as the worker sees it (a ProgressSink: report() and cancelled() from any thread) and as
// the GUI thread sees it (name, state, the newest progress).
class Job : public ProgressSink {
 public:
  Job(JobKind kind, QString name, bool cancellable);

  JobKind kind() const { return kind_; }
  const QString& name() const { return name_; }
  bool cancellable() const { return cancellable_; }
  // Shown in the status bar (a prefetch is not: the user did not ask for it).
  bool shown() const {
    return kind_ != JobKind::Prefetch && kind_ != JobKind::Score && kind_ != JobKind::Survey;
  }

  void report(double fraction, const std::string& stage) override;
  bool cancelled() const override { return cancel_.load(); }
  void cancel() { cancel_.store(true); }

  struct Progress {
    double fraction = -1;  // -1: nothing reported yet (a busy indicator)
    std::string stage;
  };
  Progress progress() const;
  JobState state() const { return state_; }  // GUI thread
  // Milliseconds since it started.
  qint64 ageMs() const { return age_.elapsed(); }
  // A view load gets a status bar row only once it has run this long: most are over sooner, and
  // a row that comes and goes repaints the whole window twice (tens of ms in software OpenGL).
  static constexpr int kQuietMs = 250;
  bool rowDelayed() const { return kind_ == JobKind::ViewLoad; }

 private:
  friend class JobManager;
  const JobKind kind_;
  const QString name_;
  const bool cancellable_;
  std::atomic<bool> cancel_{false};
  mutable std::mutex mutex_;  // guards progress_
  Progress progress_;
  JobState state_ = JobState::Running;
  QElapsedTimer age_;
};

using JobPtr = std::shared_ptr<Job>;

class JobManager : public QObject {
  Q_OBJECT
 public:
  explicit JobManager(QObject* parent = nullptr);
  ~JobManager() override;

  // What a new job of kind `incoming` does to a running one of kind `running`.
  enum class Meeting { Alongside, Supersedes, RefusedBy };
  static Meeting meet(JobKind incoming, JobKind running);

  // Starts a job under the rules: older jobs it supersedes are cancelled and dropped. Null when
  // a running job refuses it; `refusal` then says which.
  JobPtr start(JobKind kind, const QString& name, bool cancellable, QString* refusal = nullptr);
  // Supersedes the running jobs of `kind` without starting one (what was asked of them is done
  // another way: a view built ahead is shown at once).
  void supersede(JobKind kind);
  // The job's work has delivered; false when it was superseded (drop the result).
  bool finish(const JobPtr& job, JobState state);
  bool isCurrent(const JobPtr& job) const;

  const std::vector<JobPtr>& active() const { return active_; }
  // The running job of `kind`, if any.
  JobPtr running(JobKind kind) const;
  void cancel(const JobPtr& job);
  // Cancels every job and waits until no work of any is left on its lanes (closing).
  void cancelAllAndWait();

  // The lane a job of `kind` runs on, and whether that is the lane of long jobs.
  static bool isLong(JobKind kind);
  QThreadPool* lane(JobKind kind) {
    return kind == JobKind::Survey ? &idleLane_ : isLong(kind) ? &longLane_ : &interactiveLane_;
  }
  // Whether a job other than a survey is active.
  bool busy() const;

 Q_SIGNALS:
  void changed();  // a job started or ended
  // Cancel was asked for `job` (from its status bar row or its owner), on the GUI thread: an
  // owner that can end the job at once, without waiting for its worker, does so here.
  void cancelRequested(const gts::ui::JobPtr& job);

 private:
  std::vector<JobPtr> active_;
  QThreadPool interactiveLane_;
  QThreadPool longLane_;
  QThreadPool idleLane_;
};

}  // namespace gts::ui
