// Opening a dataset, loading views and stepping through them (navigation_controller.h).
#include "gts/ui/navigation_controller.h"

#include <QAction>
#include <QElapsedTimer>
#include <QLabel>
#include <QMenu>
#include <QSignalBlocker>
#include <QTimer>
#include <QTreeWidget>

#include "gts/annotate/document.h"
#include "gts/common/error.h"
#include "gts/dataset/dataset.h"
#include "gts/dataset/summary.h"
#include "gts/io/open_dataset.h"
#include "gts/ui/detection_controller.h"
#include "gts/ui/job_manager.h"
#include "gts/ui/review_survey.h"
#include "gts/ui/view_bundle.h"
#include "gts/ui/window_context.h"
#include "menu_action.h"
#include "run_in_background.h"

namespace gts::ui {

namespace {
struct Opened {
  std::shared_ptr<Dataset> dataset;
  DatasetSummary summary;
};
}  // namespace

NavigationController::NavigationController(WindowContext& context,
                                           const DetectionController& detection,
                                           QTreeWidget* browser, QLabel* statusLine,
                                           QObject* parent)
    : QObject(parent),
      context_(context),
      detection_(detection),
      browser_(browser),
      statusLine_(statusLine),
      survey_(new ReviewSurvey(
          context.jobManager(), [this](int s, int v) { return inputFor(s, v); }, this)) {
  connect(survey_, &ReviewSurvey::measured, this, [this](int s, int v, int review, int contra) {
    QTreeWidgetItem* sceneItem = browser_->topLevelItem(s);
    if (sceneItem && v < sceneItem->childCount())
      setReviewCell(sceneItem->child(v), review, contra);
  });
  connect(browser_, &QTreeWidget::itemSelectionChanged, this,
          &NavigationController::onBrowserSelection);
  connect(&detection_, &DetectionController::standingsChanged, this,
          &NavigationController::updateDetectedColumn);
}

void NavigationController::addActions(QMenu* view) {
  connect(addMenuAction(view, "actionNextView", "&Next view", Qt::Key_PageDown),
          &QAction::triggered, this, [this] { stepView(+1); });
  connect(addMenuAction(view, "actionPreviousView", "&Previous view", Qt::Key_PageUp),
          &QAction::triggered, this, [this] { stepView(-1); });
  connect(addMenuAction(view, "actionNextScene", "Next &scene", Qt::CTRL | Qt::Key_PageDown),
          &QAction::triggered, this, [this] { stepScene(+1); });
  connect(addMenuAction(view, "actionPreviousScene", "Previous s&cene", Qt::CTRL | Qt::Key_PageUp),
          &QAction::triggered, this, [this] { stepScene(-1); });
}

void NavigationController::openDataset(const QString& path, const QString& attachedModels) {
  // A new dataset supersedes the work on the open one, not a running export (JobManager).
  JobManager& jobs = context_.jobManager();
  const JobPtr job = jobs.start(JobKind::Open, "Opening " + path, true);
  statusLine_->setText("Opening " + path + " …");
  runJob<Opened>(
      this, &jobs, job,
      [path, attachedModels](Job& progress) {
        auto opened = std::make_shared<Opened>();
        opened->dataset =
            attachedModels.isEmpty()
                ? gts::openDataset(path.toStdString())
                : openDatasetWithModels(path.toStdString(), attachedModels.toStdString());
        opened->summary = summarizeDataset(*opened->dataset, progress);
        return opened;
      },
      [this, path, attachedModels](const Outcome<Opened>& result) {
        if (!result.value) {
          // The previous dataset stays open.
          statusLine_->setText(dataset_ ? QString::fromStdString(dataset_->root().string())
                                        : QString("No dataset"));
          Q_EMIT openFailed(result.error);
          return;
        }
        dataset_ = result.value->dataset;
        attachedModels_ = attachedModels;
        builder_ = std::make_shared<BundleBuilder>(dataset_);
        currentScene_ = currentViewIndex_ = -1;
        populateBrowser(result.value->summary);
        survey_->reset(builder_);
        statusLine_->setText(QString("%1 — %2, %3 scenes, %4 views")
                                 .arg(path)
                                 .arg(QString::fromStdString(dataset_->format()))
                                 .arg(dataset_->scenes().size())
                                 .arg(dataset_->viewCount()));
        Q_EMIT datasetOpened(path);
      });
}

void NavigationController::showFirstView() {
  if (dataset_ && !dataset_->scenes().empty() && !dataset_->scenes()[0].views.empty())
    showView(0, 0);
}

void NavigationController::stepView(int step) {
  if (!dataset_ || dataset_->viewCount() == 0) return;
  std::vector<std::pair<int, int>> all;  // every (scene, view) in order
  int cur = 0;
  for (std::size_t s = 0; s < dataset_->scenes().size(); ++s)
    for (std::size_t v = 0; v < dataset_->scenes()[s].views.size(); ++v) {
      if (int(s) == currentScene_ && int(v) == currentViewIndex_) cur = int(all.size());
      all.emplace_back(int(s), int(v));
    }
  const int n = int(all.size());
  const auto [s, v] = all[std::size_t(((cur + step) % n + n) % n)];
  showView(s, v);
}

void NavigationController::stepScene(int step) {
  if (!dataset_ || dataset_->scenes().empty()) return;
  const int n = int(dataset_->scenes().size());
  int s = ((std::max(currentScene_, 0) + step) % n + n) % n;
  for (int tries = 0; tries < n && dataset_->scenes()[s].views.empty(); ++tries)
    s = ((s + step) % n + n) % n;
  if (!dataset_->scenes()[s].views.empty()) showView(s, 0);
}

BundleBuilder::HypothesisInput NavigationController::inputFor(int sceneIndex, int viewIndex) const {
  BundleBuilder::HypothesisInput input;
  input.hypotheses = detection_.hypotheses();
  input.match.minScore = detection_.scoreThreshold();
  input.showRejected = detection_.showRejected();
  if (dataset_ && sceneIndex >= 0 && sceneIndex < int(dataset_->scenes().size()) &&
      viewIndex >= 0 && viewIndex < int(dataset_->scenes()[sceneIndex].views.size())) {
    const int sceneId = dataset_->scenes()[sceneIndex].id;
    const int viewId = dataset_->scenes()[sceneIndex].views[viewIndex].id;
    input.hypothesesVersion = detection_.version(sceneId, viewId);
    input.detections = detection_.breakdown(sceneId, viewId);
  }
  if (const AnnotationDocument* document = context_.openDocument()) {
    // The document lives on the GUI thread: its view of the ground truth is taken here and
    // handed to the worker by value.
    input.instances = document->instances(sceneIndex, viewIndex);
    for (const auto& key : document->keys(sceneIndex, viewIndex))
      input.edited.push_back(document->isEdited(key));
    input.revision = context_.revision();
  }
  return input;
}

void NavigationController::prefetchNext() {
  // Most people step forward through a scene: build the next view while they look at this one.
  if (!dataset_ || currentScene_ < 0) return;
  int s = currentScene_, v = currentViewIndex_ + 1;
  if (v >= int(dataset_->scenes()[s].views.size())) {
    s = (s + 1) % int(dataset_->scenes().size());
    v = 0;
  }
  if (dataset_->scenes()[s].views.empty()) return;
  auto builder = builder_;
  const BundleBuilder::HypothesisInput input = inputFor(s, v);
  JobManager& jobs = context_.jobManager();
  const JobPtr job = jobs.start(JobKind::Prefetch, "Preparing the next view", false);
  runJob<bool>(
      this, &jobs, job,
      [builder, input, s, v](Job&) {
        builder->cached(s, v, input);
        return std::make_shared<bool>(true);
      },
      [](const Outcome<bool>&) {
        // A failure is reported when the user actually goes there.
      });
}

void NavigationController::reshowCurrentView() {
  // After an edit: views whose ground truth it changed are measured again.
  survey_->refresh();
  if (currentScene_ >= 0) showView(currentScene_, currentViewIndex_);
}

bool NavigationController::showPending(int sceneIndex, int viewIndex) const {
  // A load superseded by something other than a newer show (a dataset open, the review's
  // search) is never delivered: only a load still running or a show still queued counts.
  return shownSerial_ != showSerial_ && currentScene_ == sceneIndex &&
         currentViewIndex_ == viewIndex &&
         (queuedShows_ > 0 || context_.jobManager().running(JobKind::ViewLoad));
}

void NavigationController::showView(int sceneIndex, int viewIndex) {
  if (!builder_) return;
  currentScene_ = sceneIndex;
  currentViewIndex_ = viewIndex;
  {
    // Keep the browser in step with keyboard navigation.
    const QSignalBlocker block(browser_);
    QTreeWidgetItem* sceneItem = browser_->topLevelItem(sceneIndex);
    if (sceneItem && viewIndex < sceneItem->childCount()) {
      browser_->setCurrentItem(sceneItem->child(viewIndex));
      browser_->scrollToItem(sceneItem->child(viewIndex));
    }
  }
  const SceneInfo& scene = dataset_->scenes()[std::size_t(sceneIndex)];
  const QString what = QString("Loading %1, view %2")
                           .arg(QString::fromStdString(scene.name))
                           .arg(scene.views[std::size_t(viewIndex)].id);
  JobManager& jobs = context_.jobManager();
  auto builder = builder_;
  const BundleBuilder::HypothesisInput input = inputFor(sceneIndex, viewIndex);
  auto timer = std::make_shared<QElapsedTimer>();
  timer->start();
  const long serial = ++showSerial_;
  // A view built ahead is shown on the next turn of the event loop, before the window repaints:
  // going through a job would first draw "Loading ..." and the job's row, and in software
  // OpenGL every repaint of the window costs tens of milliseconds.
  if (auto ready = builder->ready(sceneIndex, viewIndex, input)) {
    jobs.supersede(JobKind::ViewLoad);  // an older load would overwrite this view
    ++queuedShows_;
    QMetaObject::invokeMethod(
        this,
        [this, ready, timer, serial] {
          --queuedShows_;
          if (serial == showSerial_) finishShow(ready, QString(), timer->elapsed());
        },
        Qt::QueuedConnection);
    return;
  }
  // "Loading ..." only for a load that takes a while: most are over before it would be read,
  // and the line drawn in between costs a repaint of the window.
  QTimer::singleShot(Job::kQuietMs, this, [this, what, serial] {
    if (serial == showSerial_ && context_.jobManager().running(JobKind::ViewLoad))
      statusLine_->setText(what + " …");
  });
  // A newer view load supersedes this one: the user moved on, its view is dropped.
  const JobPtr job = jobs.start(JobKind::ViewLoad, what, false);
  runJob<ViewBundle>(
      this, &jobs, job,
      [builder, input, sceneIndex, viewIndex](Job&) {
        return std::const_pointer_cast<ViewBundle>(builder->cached(sceneIndex, viewIndex, input));
      },
      [this, timer, serial](const Outcome<ViewBundle>& result) {
        if (serial == showSerial_) finishShow(result.value, result.error, timer->elapsed());
      });
}

void NavigationController::finishShow(const std::shared_ptr<const ViewBundle>& loaded,
                                      const QString& error, qint64 elapsedMs) {
  shownSerial_ = showSerial_;  // older shows' deliveries are dropped before they get here
  const SceneInfo& scene = dataset_->scenes()[std::size_t(currentScene_)];
  if (!loaded) {
    // The view the browser selects is the one shown, even when it cannot be loaded.
    markBrowserItem(error);
    statusLine_->setText(QString("%1 — scene %2, view %3: cannot be loaded")
                             .arg(QString::fromStdString(dataset_->root().string()))
                             .arg(scene.id)
                             .arg(scene.views[std::size_t(currentViewIndex_)].id));
    Q_EMIT viewLoadFailed(currentScene_, currentViewIndex_, error);
    context_.reportError("Cannot load view: " + error);
    return;
  }
  markBrowserItem(QString());
  Q_EMIT bundleLoaded(loaded);
  const auto bundle = context_.currentBundle();
  if (!bundle) return;
  updateReviewCount();
  survey_->setShown(bundle->sceneIndex, bundle->viewIndex);
  const View& v = *bundle->view;
  statusLine_->setText(QString("%1 — scene %2, view %3: %4 instances, %5 hypotheses (%6 ms)")
                           .arg(QString::fromStdString(dataset_->root().string()))
                           .arg(v.sceneId)
                           .arg(v.viewId)
                           .arg(v.instances.size())
                           .arg(bundle->hypotheses.size())
                           .arg(elapsedMs));
  Q_EMIT viewShown(bundle->sceneIndex, bundle->viewIndex);
  prefetchNext();
}

}  // namespace gts::ui
