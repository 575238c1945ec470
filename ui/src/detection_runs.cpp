// Detection -> Run on this view / scene / whole dataset, and Cancel: the built-in detector as a
// background job whose finished views land in the window while the rest still run.
#include <QTimer>
#include <algorithm>
#include <optional>

#include "detection_state.h"
#include "gts/common/error.h"
#include "gts/dataset/dataset.h"
#include "gts/detect/blend.h"
#include "gts/detect/params.h"
#include "gts/detect/run.h"
#include "gts/ui/detection_controller.h"
#include "gts/ui/job_manager.h"
#include "gts/ui/view_bundle.h"
#include "gts/ui/window_context.h"
#include "run_in_background.h"

namespace gts::ui {

namespace {

struct RunOutcome {
  std::shared_ptr<LoadedDetector> detector;
  detect::DetectViewsResult result;
};

// How a run detects: the method, and the global verification after it.
struct RunSettings {
  detect::BlendMethod method;
  detect::VerifyMethod verify;
  bool physics;
};

// The models of `folder`, checked against the dataset as it is now, and a detector on them with
// `settings` (blending reads the blender beside the models; the verification renders the
// dataset's meshes, and leaves an object without one to the rules).
std::shared_ptr<LoadedDetector> loadDetector(const QString& folder, const Dataset& dataset,
                                             const RunSettings& settings) {
  const detect::BlendMethod method = settings.method;
  auto loaded = std::make_shared<LoadedDetector>();
  loaded->folder = folder;
  loaded->method = method;
  loaded->verify = settings.verify;
  loaded->physics = settings.physics;
  loaded->models = std::make_unique<detect::ModelSet>(detect::readModelSet(folder.toStdString()));
  detect::requireCurrent(*loaded->models, dataset, folder.toStdString());
  detect::DetectorParams params;
  params.blending = method;
  params.verify.method = settings.verify;
  params.verify.physics = settings.physics;
  std::optional<detect::BlenderSet> blenders;
  if (method != detect::BlendMethod::None)
    blenders = detect::readBlenderSet(detect::blenderFileOf(folder.toStdString()));
  loaded->detector =
      std::make_unique<detect::Detector>(*loaded->models, params, blenders ? &*blenders : nullptr);
  if (settings.verify != detect::VerifyMethod::None)
    loaded->detector->setMeshes([&dataset](int id) -> std::shared_ptr<const Mesh> {
      try {
        return dataset.mesh(id);
      } catch (const Error&) {
        return nullptr;
      }
    });
  auto info = std::make_shared<detect::DetectionRun>();
  info->models = folder.toStdString();
  info->dataset = dataset.root().string();
  info->paramsJson = detect::detectorParamsJson(loaded->detector->params());
  for (int m = 0; m < detect::kModalities; ++m)
    info->tolerances[std::size_t(m)] = loaded->detector->tolerances()[std::size_t(m)];
  loaded->info = std::move(info);
  return loaded;
}

}  // namespace

bool DetectionController::isDetecting() const {
  return context_.jobManager().running(JobKind::Detect) != nullptr;
}

void DetectionController::cancelDetection() {
  // Through the manager, which tells endCancelledRun (as it does for the job's own Cancel).
  context_.jobManager().cancel(context_.jobManager().running(JobKind::Detect));
}

void DetectionController::endCancelledRun(const JobPtr& job) {
  if (job->kind() != JobKind::Detect || !context_.jobManager().isCurrent(job)) return;
  // The job ends now, with the views finished so far: a worker may still be reading a view's
  // cloud (not cancellable) for a few hundred milliseconds, and whatever it delivers after this
  // is dropped with the inbox.
  const std::shared_ptr<DetectionInbox> inbox = inbox_;
  if (inbox) drainInbox();
  drainTimer_->stop();
  inbox_.reset();
  context_.jobManager().finish(job, JobState::Cancelled);
  cancelled_.insert(queued_.begin(), queued_.end());  // marked in the Dataset dock
  queued_.clear();
  Q_EMIT standingsChanged();
  if (!inbox) return;
  {
    std::lock_guard<std::mutex> lock(inbox->mutex);
    if (inbox->detector) detector_ = inbox->detector;
  }
  context_.showStatus(QString("Detection cancelled: %1 of %2 views done, their results kept")
                          .arg(inbox->landed)
                          .arg(inbox->requested),
                      10000);
  Q_EMIT detectionFinished(inbox->landed, inbox->requested, true);
}

void DetectionController::runDetection(Scope scope) {
  const std::shared_ptr<Dataset> dataset = context_.openDatasetPtr();
  const std::shared_ptr<const ViewBundle> bundle = context_.currentBundle();
  if (!dataset || (scope != Scope::Dataset && !bundle)) {
    context_.reportError("Nothing to detect in: open a dataset and go to a view first");
    Q_EMIT detectionFailed("no view");
    return;
  }
  std::vector<detect::ViewIndex> views;
  QString what;
  if (scope == Scope::View) {
    views.push_back({std::size_t(bundle->sceneIndex), std::size_t(bundle->viewIndex)});
    what = QString("view %1").arg(bundle->view->viewId);
  } else {
    for (std::size_t s = 0; s < dataset->scenes().size(); ++s) {
      if (scope == Scope::Scene && int(s) != bundle->sceneIndex) continue;
      for (std::size_t v = 0; v < dataset->scenes()[s].views.size(); ++v)
        views.push_back({s, v});
    }
    what = scope == Scope::Scene
               ? "scene " + QString::fromStdString(dataset->scenes()[bundle->sceneIndex].name)
               : QString("the whole dataset");
  }
  const QString folder = modelsFolder();
  QString refusal;
  const JobPtr job = context_.jobManager().start(
      JobKind::Detect, QString("Detecting in %1 (%2 views)").arg(what).arg(views.size()), true,
      &refusal);
  if (!job) {
    context_.reportError("Cannot detect now: " + refusal);
    Q_EMIT detectionFailed(refusal);
    return;
  }
  queued_.clear();
  for (const detect::ViewIndex& v : views) {
    const SceneInfo& scene = dataset->scenes()[v.scene];
    const ViewKey key{scene.id, scene.views[v.view].id};
    queued_.insert(key);
    cancelled_.erase(key);
    failed_.erase(key);
  }
  Q_EMIT standingsChanged();
  auto inbox = std::make_shared<DetectionInbox>();
  inbox->replaceAll = hypotheses_ && breakdowns_.empty();
  inbox->requested = int(views.size());
  inbox_ = inbox;
  drainTimer_->start();
  const RunSettings settings{method_, verify_, physics_};
  std::shared_ptr<LoadedDetector> cached =
      detector_ && detector_->folder == folder && detector_->method == settings.method &&
              detector_->verify == settings.verify && detector_->physics == settings.physics
          ? detector_
          : nullptr;
  const int requested = int(views.size());
  runJob<RunOutcome>(
      this, &context_.jobManager(), job,
      [dataset, folder, cached, views, inbox, settings](Job& progress) {
        auto out = std::make_shared<RunOutcome>();
        progress.report(0, settings.physics ? "loading the models and their convex parts"
                                            : "loading the models");
        out->detector = cached ? cached : loadDetector(folder, *dataset, settings);
        {
          std::lock_guard<std::mutex> lock(inbox->mutex);
          inbox->info = out->detector->info;
          inbox->detector = out->detector;
        }
        out->result = detect::detectViews(
            *dataset, *out->detector->detector, views, progress,
            [&inbox](const detect::ViewIndex&, int sceneId, int viewId,
                     detect::ViewDetections&& d) {
              auto shared = std::make_shared<const detect::ViewDetections>(std::move(d));
              std::lock_guard<std::mutex> lock(inbox->mutex);
              inbox->views.push_back({sceneId, viewId, std::move(shared)});
            });
        return out;
      },
      [this, inbox, requested](const Outcome<RunOutcome>& outcome) {
        if (inbox != inbox_) return;  // results cleared (another dataset) meanwhile
        drainInbox();
        drainTimer_->stop();
        inbox_.reset();
        // What is still queued now did not land: the run failed there, or stopped before it.
        std::set<ViewKey>& missed =
            outcome.value && outcome.value->result.cancelled ? cancelled_ : failed_;
        missed.insert(queued_.begin(), queued_.end());
        queued_.clear();
        Q_EMIT standingsChanged();
        if (!outcome.value) {
          context_.reportError("Cannot detect: " + outcome.error);
          Q_EMIT detectionFailed(outcome.error);
          return;
        }
        detector_ = outcome.value->detector;
        const detect::DetectViewsResult& r = outcome.value->result;
        QString message =
            r.cancelled ? QString(
                              "Detection cancelled: %1 of %2 views done, their "
                              "results kept")
                              .arg(r.done)
                              .arg(requested)
                        : QString("Detected in %1 view%2").arg(r.done).arg(r.done == 1 ? "" : "s");
        if (!r.failures.empty())
          message += QString("; %1 failed: %2")
                         .arg(r.failures.size())
                         .arg(QString::fromStdString(r.failures.front()));
        if (r.failures.empty())
          context_.showStatus(message, 10000);
        else
          context_.reportError(message);
        Q_EMIT detectionFinished(r.done, requested, r.cancelled);
      });
}

void DetectionController::drainInbox() {
  const std::shared_ptr<DetectionInbox> inbox = inbox_;
  if (!inbox) return;
  std::vector<DetectionInbox::Landed> landed;
  std::shared_ptr<const detect::DetectionRun> info;
  {
    std::lock_guard<std::mutex> lock(inbox->mutex);
    landed.swap(inbox->views);
    info = inbox->info;
  }
  if (landed.empty()) return;
  // A copy with the new views: bundles being built on workers still read the old set.
  auto set = std::make_shared<HypothesisSet>();
  if (!inbox->replaceAll || inbox->landed > 0) {
    if (hypotheses_) *set = *hypotheses_;
  } else {
    breakdowns_.clear();  // imported results give way to the run
  }
  inbox->landed += int(landed.size());
  for (DetectionInbox::Landed& v : landed) {
    set->setView(v.sceneId, v.viewId, detect::toHypotheses(*v.detections, v.sceneId, v.viewId));
    breakdowns_[{v.sceneId, v.viewId}] = std::move(v.detections);
    viewVersions_[{v.sceneId, v.viewId}] = ++nextVersion_;
    queued_.erase({v.sceneId, v.viewId});
  }
  hypotheses_ = std::move(set);
  if (info) runInfo_ = info;
  resultFiles_.clear();  // the results now differ from any file
  unsavedRun_ = true;
  updateActions();
  Q_EMIT viewsDetected(int(landed.size()));
  Q_EMIT standingsChanged();
  // Only a view on show needs building again; the scores always move.
  const std::shared_ptr<const ViewBundle> shown = context_.currentBundle();
  const bool shownLanded =
      shown && shown->view &&
      std::any_of(landed.begin(), landed.end(), [&](const DetectionInbox::Landed& v) {
        return v.sceneId == shown->view->sceneId && v.viewId == shown->view->viewId;
      });
  if (shownLanded)
    Q_EMIT resultsChanged();
  else
    Q_EMIT scoresStale();
}

}  // namespace gts::ui
