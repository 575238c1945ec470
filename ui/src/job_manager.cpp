#include "gts/ui/job_manager.h"

#include <QThread>
#include <algorithm>

namespace gts::ui {

Job::Job(JobKind kind, QString name, bool cancellable)
    : kind_(kind), name_(std::move(name)), cancellable_(cancellable) {
  age_.start();
}

void Job::report(double fraction, const std::string& stage) {
  std::lock_guard<std::mutex> lock(mutex_);
  progress_.fraction = std::clamp(fraction, 0.0, 1.0);
  progress_.stage = stage;
}

Job::Progress Job::progress() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return progress_;
}

JobManager::JobManager(QObject* parent) : QObject(parent) {
  // One thread per core on each lane, at least two: a view load and a prefetch, or an export
  // and a detection, run side by side.
  const int threads = std::max(2, QThread::idealThreadCount());
  interactiveLane_.setMaxThreadCount(threads);
  longLane_.setMaxThreadCount(threads);
  idleLane_.setMaxThreadCount(1);
}

bool JobManager::busy() const {
  return std::any_of(active_.begin(), active_.end(),
                     [](const JobPtr& j) { return j->kind() != JobKind::Survey; });
}

bool JobManager::isLong(JobKind kind) {
  switch (kind) {
    case JobKind::Export:
    case JobKind::AutoLabel:
    case JobKind::Train:
    case JobKind::Detect:
    case JobKind::Evaluate:
    case JobKind::SaveResults:
      return true;
    default:
      return false;
  }
}

JobManager::~JobManager() {
  cancelAllAndWait();
}

JobManager::Meeting JobManager::meet(JobKind incoming, JobKind running) {
  switch (incoming) {
    case JobKind::Open:
      return running == JobKind::Export || running == JobKind::SaveResults ? Meeting::Alongside
                                                                           : Meeting::Supersedes;
    case JobKind::ViewLoad:
    case JobKind::Prefetch:
    case JobKind::Import:
    case JobKind::Score:
    case JobKind::Survey:
    case JobKind::Evaluate:
      return running == incoming ? Meeting::Supersedes : Meeting::Alongside;
    case JobKind::Export:
    case JobKind::AutoLabel:
      return running == JobKind::Export || running == JobKind::AutoLabel ? Meeting::RefusedBy
                                                                         : Meeting::Alongside;
    case JobKind::Snap:
    case JobKind::SaveResults:
      return running == incoming ? Meeting::RefusedBy : Meeting::Alongside;
    case JobKind::Train:
    case JobKind::Detect:
      return running == JobKind::Train || running == JobKind::Detect ? Meeting::RefusedBy
                                                                     : Meeting::Alongside;
  }
  return Meeting::Alongside;
}

namespace {
QString refusalText(const Job& running) {
  switch (running.kind()) {
    case JobKind::Export:
      return "an export is running (" + running.name() + ")";
    case JobKind::AutoLabel:
      return "the automatic labels are being computed";
    case JobKind::Snap:
      return "a snap is running";
    case JobKind::SaveResults:
      return "another save is running (" + running.name() + ")";
    case JobKind::Train:
      return "the models are being trained";
    case JobKind::Detect:
      return "a detection is running (" + running.name() + ")";
    default:
      return running.name() + " is running";
  }
}
}  // namespace

JobPtr JobManager::start(JobKind kind, const QString& name, bool cancellable, QString* refusal) {
  for (const JobPtr& j : active_)
    if (meet(kind, j->kind()) == Meeting::RefusedBy) {
      if (refusal) *refusal = refusalText(*j);
      return nullptr;
    }
  std::vector<JobPtr> kept;
  for (const JobPtr& j : active_) {
    if (meet(kind, j->kind()) == Meeting::Supersedes) {
      j->cancel();
      j->state_ = JobState::Superseded;
    } else {
      kept.push_back(j);
    }
  }
  active_ = std::move(kept);
  auto job = std::make_shared<Job>(kind, name, cancellable);
  active_.push_back(job);
  Q_EMIT changed();
  return job;
}

void JobManager::supersede(JobKind kind) {
  const auto before = active_.size();
  active_.erase(std::remove_if(active_.begin(), active_.end(),
                               [kind](const JobPtr& j) {
                                 if (j->kind() != kind) return false;
                                 j->cancel();
                                 j->state_ = JobState::Superseded;
                                 return true;
                               }),
                active_.end());
  if (active_.size() != before) Q_EMIT changed();
}

bool JobManager::isCurrent(const JobPtr& job) const {
  return std::find(active_.begin(), active_.end(), job) != active_.end();
}

bool JobManager::finish(const JobPtr& job, JobState state) {
  const auto it = std::find(active_.begin(), active_.end(), job);
  if (it == active_.end()) return false;  // superseded: its result is no longer wanted
  job->state_ = state;
  active_.erase(it);
  Q_EMIT changed();
  return true;
}

JobPtr JobManager::running(JobKind kind) const {
  for (const JobPtr& j : active_)
    if (j->kind() == kind) return j;
  return nullptr;
}

void JobManager::cancel(const JobPtr& job) {
  if (!job || !job->cancellable() || job->cancelled()) return;
  job->cancel();
  Q_EMIT cancelRequested(job);
}

void JobManager::cancelAllAndWait() {
  for (const JobPtr& j : active_) {
    j->cancel();
    j->state_ = JobState::Cancelled;
  }
  const bool had = !active_.empty();
  active_.clear();
  // The work of every job (superseded ones too) runs on the lanes; once it has returned,
  // nothing of this window is touched by a worker any more. Deliveries still queued are dropped
  // by their owner guard.
  interactiveLane_.waitForDone();
  longLane_.waitForDone();
  idleLane_.waitForDone();
  if (had) Q_EMIT changed();
}

}  // namespace gts::ui
