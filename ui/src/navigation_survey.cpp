// The review survey: the Dataset dock's Review column for views not shown yet. The count of a
// view the user has not opened would otherwise be its unknown labels alone, and a view whose
// instances the measurement flags would look done (navigation_controller.h).
#include <QTimer>
#include <QTreeWidget>
#include <algorithm>
#include <chrono>
#include <functional>
#include <thread>

#include "gts/dataset/dataset.h"
#include "gts/ui/job_manager.h"
#include "gts/ui/navigation_controller.h"
#include "gts/ui/view_bundle.h"
#include "gts/ui/window_context.h"
#include "run_in_background.h"

namespace gts::ui {

namespace {

// What the measurement of a view depends on in its ground truth: the instances' objects, poses,
// labels, fractions and where their labels came from. Views whose fingerprint did not change
// since they were measured are not measured again.
std::size_t fingerprintOf(const std::optional<std::vector<GtInstance>>& instances) {
  std::size_t h = 0;
  auto mix = [&h](std::size_t v) { h ^= v + 0x9e3779b97f4a7c15ULL + (h << 6) + (h >> 2); };
  if (!instances) return 1;
  for (const GtInstance& g : *instances) {
    mix(std::hash<int>()(g.objectId));
    for (int k = 0; k < 16; ++k)
      mix(std::hash<double>()(g.pose.matrix().data()[k]));
    mix(std::hash<int>()(int(g.label)));
    mix(std::hash<double>()(g.visibleFraction.value_or(-1.0)));
    mix(std::hash<int>()(int(g.provenance)));
  }
  return h;
}

}  // namespace

void NavigationController::scheduleSurvey(int delayMs) {
  if (!surveyDelay_) {
    surveyDelay_ = new QTimer(this);
    surveyDelay_->setSingleShot(true);
    connect(surveyDelay_, &QTimer::timeout, this, &NavigationController::startSurvey);
  }
  surveyDelay_->start(delayMs);  // restarted by every call: a run of edits leads to one survey
}

void NavigationController::startSurvey() {
  if (!dataset_ || !builder_) return;
  struct Item {
    int scene, view;
    std::size_t fingerprint;
    BundleBuilder::HypothesisInput input;
  };
  // The inputs are taken here: the document lives on this thread.
  std::vector<Item> todo;
  for (int s = 0; s < int(dataset_->scenes().size()); ++s)
    for (int v = 0; v < int(dataset_->scenes()[std::size_t(s)].views.size()); ++v) {
      if (s == currentScene_ && v == currentViewIndex_) continue;  // its bundle says already
      BundleBuilder::HypothesisInput input = inputFor(s, v);
      input.hypotheses.reset();  // the count does not depend on the detections
      input.detections.reset();
      const std::size_t fp = fingerprintOf(input.instances);
      const auto it = surveyedWith_.find({s, v});
      if (it != surveyedWith_.end() && it->second == fp) continue;
      todo.push_back({s, v, fp, std::move(input)});
    }
  if (todo.empty()) return;
  JobManager& jobs = context_.jobManager();
  const JobPtr job = jobs.start(JobKind::Survey, "Measuring the views for review", true);
  surveyRemaining_ = int(todo.size());
  // A queue of its own: a superseded survey's worker, still finishing a view, fills the old one.
  surveyMutex_ = std::make_shared<std::mutex>();
  surveyQueue_ = std::make_shared<std::vector<Surveyed>>();
  if (!surveyPoll_) {
    // The worker's results are picked up a few times a second rather than posted one by one
    // to an object that may be gone by then.
    surveyPoll_ = new QTimer(this);
    surveyPoll_->setInterval(250);
    connect(surveyPoll_, &QTimer::timeout, this, &NavigationController::applySurveyed);
  }
  surveyPoll_->start();
  auto builder = builder_;
  auto others = jobs.othersActive();
  auto mutex = surveyMutex_;
  auto queue = surveyQueue_;
  runJob<int>(
      this, &jobs, job,
      [builder, todo = std::move(todo), others, mutex, queue](Job& progress) {
        // Only while no other job runs: a view load, a detection or an export goes first.
        auto waitForNoOtherJob = [&] {
          while (others->load() > 0) {
            progress.throwIfCancelled();
            std::this_thread::sleep_for(std::chrono::milliseconds(40));
          }
          progress.throwIfCancelled();
        };
        // Every mesh first: a view the user jumps to later need not read its objects' meshes.
        waitForNoOtherJob();
        builder->loadMeshes(progress);
        int measured = 0;
        for (std::size_t k = 0; k < todo.size(); ++k) {
          waitForNoOtherJob();
          progress.report(double(k) / double(todo.size()), "measuring the views for review");
          const Item& item = todo[k];
          Surveyed done{item.scene, item.view, item.fingerprint, {}};
          try {
            done.count = countReview(*builder->build(item.scene, item.view, item.input));
          } catch (const std::exception&) {
            continue;  // a view that cannot be loaded says so when it is shown
          }
          std::lock_guard<std::mutex> lock(*mutex);
          queue->push_back(done);
          ++measured;
        }
        return std::make_shared<int>(measured);
      },
      [this](const Outcome<int>& result) {
        applySurveyed();
        surveyPoll_->stop();
        surveyRemaining_ = 0;
        if (result.value) Q_EMIT surveyFinished(*result.value);
      });
}

void NavigationController::applySurveyed() {
  std::vector<Surveyed> ready;
  {
    std::lock_guard<std::mutex> lock(*surveyMutex_);
    ready.swap(*surveyQueue_);
  }
  for (const Surveyed& r : ready) {
    surveyRemaining_ = std::max(0, surveyRemaining_ - 1);
    surveyedWith_[{r.scene, r.view}] = r.fingerprint;
    // The view on screen is counted from its own, newer bundle.
    if (r.scene == currentScene_ && r.view == currentViewIndex_) continue;
    QTreeWidgetItem* sceneItem = browser_->topLevelItem(r.scene);
    if (sceneItem && r.view < sceneItem->childCount())
      setReviewCell(sceneItem->child(r.view), r.count);
  }
}

}  // namespace gts::ui
