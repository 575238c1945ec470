#include "gts/ui/review_survey.h"

#include <QTimer>
#include <tuple>
#include <utility>

#include "gts/common/parallel.h"
#include "gts/ui/job_manager.h"
#include "gts/ui/view_bundle.h"
#include "run_in_background.h"

#if defined(__linux__)
#include <sys/resource.h>
#include <unistd.h>
#endif

namespace gts::ui {

ReviewCount reviewCountOf(const ViewBundle& bundle) {
  ReviewCount count;
  for (std::size_t i = 0; i < bundle.view->instances.size(); ++i) {
    count.review += (i < bundle.needsReview.size() && bundle.needsReview[i]) ||
                    bundle.view->instances[i].label == VisibilityLabel::Unknown;
    count.contradicted += i < bundle.contradicted.size() && bundle.contradicted[i];
  }
  return count;
}

namespace {

// What the measurement of a view depends on in its ground truth: the instances' objects, poses,
// labels, fractions and where their labels came from.
std::size_t fingerprintOf(const BundleBuilder::HypothesisInput& input) {
  std::size_t h = 0;
  auto mix = [&h](std::size_t v) { h ^= v + 0x9e3779b97f4a7c15ULL + (h << 6) + (h >> 2); };
  if (!input.instances) return 1;
  for (const GtInstance& g : *input.instances) {
    mix(std::hash<int>()(g.objectId));
    for (int k = 0; k < 16; ++k)
      mix(std::hash<double>()(g.pose.matrix().data()[k]));
    mix(std::hash<int>()(int(g.label)));
    mix(std::hash<double>()(g.visibleFraction.value_or(-1.0)));
    mix(std::hash<int>()(int(g.provenance)));
  }
  return h;
}

// Lowers the calling thread (the idle lane's only thread) once. Not Qt's IdlePriority: a thread
// at SCHED_IDLE gets next to no CPU while anything else runs, so closing the window (which waits
// for the view being measured) could wait for as long as another program keeps the cores busy;
// at nice 10 it still gets a tenth of a contended core.
void lowerThisThreadOnce() {
#if defined(__linux__)
  static thread_local bool lowered = false;
  if (lowered) return;
  lowered = true;
  setpriority(PRIO_PROCESS, id_t(gettid()), 10);  // best effort: full priority if refused
#endif
}

struct Measured {
  ReviewCount count;
  bool ok = false;  // false: the view cannot be loaded (it says so when shown)
};

}  // namespace

ReviewSurvey::ReviewSurvey(JobManager& jobs, InputFor inputFor, QObject* parent)
    : QObject(parent), jobs_(jobs), inputFor_(std::move(inputFor)), idle_(new QTimer(this)) {
  idle_->setSingleShot(true);
  idle_->setInterval(kIdleMs);
  connect(idle_, &QTimer::timeout, this, &ReviewSurvey::measureNext);
  connect(&jobs_, &JobManager::changed, this, &ReviewSurvey::onJobsChanged);
}

void ReviewSurvey::reset(std::shared_ptr<BundleBuilder> builder) {
  builder_ = std::move(builder);
  ++generation_;
  measuring_ = false;
  measuredWith_.clear();
  todo_.clear();
  measuredSinceEmpty_ = 0;
  shown_ = {-1, -1};
  refresh();
}

void ReviewSurvey::setShown(int scene, int view) {
  shown_ = {scene, view};
  measuredWith_[shown_] = fingerprintOf(inputFor_(scene, view));
  idle_->start();  // the user is moving: wait for a quiet second again
}

void ReviewSurvey::refresh() {
  if (!builder_) return;
  todo_.clear();
  const Dataset& dataset = *builder_->dataset();
  for (int s = 0; s < int(dataset.scenes().size()); ++s)
    for (int v = 0; v < int(dataset.scenes()[std::size_t(s)].views.size()); ++v) {
      if (std::make_pair(s, v) == shown_) continue;  // counted by its own bundle
      const auto it = measuredWith_.find({s, v});
      if (it == measuredWith_.end() || it->second != fingerprintOf(inputFor_(s, v)))
        todo_.emplace_back(s, v);
    }
  if (!todo_.empty() && !jobs_.busy()) idle_->start();
}

void ReviewSurvey::onJobsChanged() {
  // Another job started: wait until none is left, then for a quiet second.
  if (jobs_.busy())
    idle_->stop();
  else if (!todo_.empty() && !measuring_)
    idle_->start();
}

void ReviewSurvey::measureNext() {
  if (measuring_ || !builder_ || jobs_.busy()) return;
  // The input is taken here: the document lives on this thread.
  BundleBuilder::HypothesisInput input;
  std::size_t fingerprint = 0;
  int scene = -1, view = -1;
  while (!todo_.empty() && scene < 0) {
    std::tie(scene, view) = todo_.front();
    todo_.pop_front();
    input = inputFor_(scene, view);
    fingerprint = fingerprintOf(input);
    // The view shown is counted by its own bundle, and one shown since it was queued is
    // measured already.
    const auto it = measuredWith_.find({scene, view});
    if (std::make_pair(scene, view) == shown_ ||
        (it != measuredWith_.end() && it->second == fingerprint))
      scene = -1;
  }
  if (scene < 0) return;
  input.hypotheses.reset();  // the count does not depend on the detections
  input.detections.reset();
  const JobPtr job = jobs_.start(JobKind::Survey, "Measuring the views for review", true);
  if (!job) return;
  measuring_ = true;
  auto builder = builder_;
  const long generation = generation_;
  runJob<Measured>(
      this, &jobs_, job,
      [builder, input, scene, view](Job& progress) {
        lowerThisThreadOnce();
        const SerialOnThisThread serial;
        progress.throwIfCancelled();
        auto out = std::make_shared<Measured>();
        try {
          const auto bundle = builder->build(scene, view, input, nullptr, Dataset::CacheUse::Peek);
          out->count = reviewCountOf(*bundle);
          out->ok = true;
        } catch (const std::exception&) {
        }
        return out;
      },
      [this, generation, fingerprint, scene, view](const Outcome<Measured>& r) {
        if (generation != generation_) return;
        measuring_ = false;
        if (r.value) {
          measuredWith_[{scene, view}] = fingerprint;
          ++measuredSinceEmpty_;
          // The view shown meanwhile is counted from its own, newer bundle.
          if (r.value->ok && std::make_pair(scene, view) != shown_)
            Q_EMIT measured(scene, view, r.value->count.review, r.value->count.contradicted);
        }
        while (!todo_.empty() && todo_.front() == shown_)
          todo_.pop_front();
        if (todo_.empty()) {
          Q_EMIT finished(std::exchange(measuredSinceEmpty_, 0));
          return;
        }
        // On at once while the window stays free; otherwise after the next quiet second.
        if (!jobs_.busy()) QTimer::singleShot(0, this, &ReviewSurvey::measureNext);
      });
}

}  // namespace gts::ui
