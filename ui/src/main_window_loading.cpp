// Main window: opening datasets, importing results and loading views, all off the GUI thread.
// Each is a job: a newer open, view load or import supersedes the older one, whose result is
// then dropped, so a slow load can never overwrite what the user moved on to.
#include <QElapsedTimer>
#include <QLabel>
#include <QSignalBlocker>
#include <QStatusBar>
#include <QTreeWidget>
#include <algorithm>

#include "gts/annotate/document.h"
#include "gts/common/error.h"
#include "gts/dataset/dataset.h"
#include "gts/dataset/summary.h"
#include "gts/io/open_dataset.h"
#include "gts/ui/bundle_builder.h"
#include "gts/ui/detection_controller.h"
#include "gts/ui/image_view.h"
#include "gts/ui/main_window.h"
#include "run_in_background.h"

namespace gts::ui {

namespace {
struct Opened {
  std::shared_ptr<Dataset> dataset;
  DatasetSummary summary;
};
}  // namespace

void MainWindow::openDataset(const QString& path) {
  // A new dataset supersedes the work on the open one, not a running export (JobManager).
  const JobPtr job = jobs_->start(JobKind::Open, "Opening " + path, true);
  statusLabel_->setText("Opening " + path + " …");
  runJob<Opened>(
      this, jobs_, job,
      [path](Job& progress) {
        auto opened = std::make_shared<Opened>();
        opened->dataset = gts::openDataset(path.toStdString());
        opened->summary = summarizeDataset(*opened->dataset, progress);
        return opened;
      },
      [this, path](const Outcome<Opened>& result) {
        if (!result.value) {
          // The previous dataset stays open.
          statusLabel_->setText(dataset_ ? QString::fromStdString(dataset_->root().string())
                                         : QString("No dataset"));
          pending_.reset();  // its project must not attach to the next dataset opened
          reportError("Cannot open dataset: " + result.error);
          Q_EMIT openFailed(result.error);
          return;
        }
        // The previous work is replaced: its sidecar is obsolete (the user was asked to save),
        // and a plain dataset belongs to no project until it is saved as one.
        discardAutosave();
        if (!pending_) {
          projectFile_.clear();
          restoredUnsaved_ = false;
        }
        dataset_ = result.value->dataset;
        builder_ = std::make_shared<BundleBuilder>(dataset_);
        resetDocument();
        bundle_.reset();
        currentScene_ = currentViewIndex_ = -1;
        selectedInstance_ = selectedHypothesis_ = -1;
        populateBrowser(result.value->summary);
        std::map<int, QString> names;
        for (const ObjectModel& m : dataset_->models())
          names[m.id] = QString::fromStdString(m.name);
        imageView_->setObjectNames(names);
        statusLabel_->setText(QString("%1 — %2, %3 scenes, %4 views")
                                  .arg(path)
                                  .arg(QString::fromStdString(dataset_->format()))
                                  .arg(dataset_->scenes().size())
                                  .arg(dataset_->viewCount()));
        setWindowTitle("GT Studio — " + path + "[*]");
        setWindowModified(hasUnsavedChanges());
        addRecent(path);
        detection_->clear();
        scheduleRescore();  // clears the scores of the previous dataset
        Q_EMIT datasetOpened(path);
        if (restorePendingProject()) return;
        if (!dataset_->scenes().empty() && !dataset_->scenes()[0].views.empty()) showView(0, 0);
      });
}

void MainWindow::populateBrowser(const DatasetSummary& summary) {
  const QSignalBlocker block(browser_);
  browser_->clear();
  std::size_t flat = 0;  // index into summary.perView, which is in scene/view order
  for (std::size_t s = 0; s < dataset_->scenes().size(); ++s) {
    const SceneInfo& scene = dataset_->scenes()[s];
    auto* sceneItem = new QTreeWidgetItem(browser_);
    sceneItem->setText(0, QString::fromStdString(scene.name));
    sceneItem->setText(1, QString::number(scene.views.size()));
    sceneItem->setData(0, Qt::UserRole, QPoint(int(s), -1));
    int sceneInstances = 0, sceneReview = 0;
    for (std::size_t v = 0; v < scene.views.size(); ++v) {
      const ViewSummary& vs = summary.perView[flat++];
      // Labels that need a look: none yet, or a fraction that contradicts the label.
      const auto unknown = vs.labels.find(VisibilityLabel::Unknown);
      const int review = unknown == vs.labels.end() ? 0 : unknown->second;
      auto* viewItem = new QTreeWidgetItem(sceneItem);
      viewItem->setText(0, QString("view %1").arg(scene.views[v].id));
      viewItem->setData(0, Qt::UserRole, QPoint(int(s), int(v)));
      viewItem->setText(2, QString::number(vs.instances));
      viewItem->setText(3, review ? QString::number(review) : QString());
      viewItem->setData(3, Qt::UserRole, review);
      viewItem->setToolTip(3,
                           "Labels still unknown (the instances the measurement flags are "
                           "counted once the view has been shown)");
      sceneInstances += vs.instances;
      sceneReview += review;
    }
    sceneItem->setText(2, QString::number(sceneInstances));
    sceneItem->setText(3, sceneReview ? QString::number(sceneReview) : QString());
  }
  browser_->expandToDepth(0);
}

void MainWindow::updateReviewCount() {
  // Once a view is built its measurement says which instances need review: those, and the
  // labels still unknown, replace the count of unknown labels alone.
  QTreeWidgetItem* item = currentBrowserItem();
  if (!item || !bundle_) return;
  int review = 0;
  for (std::size_t i = 0; i < bundle_->view->instances.size(); ++i)
    review += (i < bundle_->needsReview.size() && bundle_->needsReview[i]) ||
              bundle_->view->instances[i].label == VisibilityLabel::Unknown;
  item->setText(3, review ? QString::number(review) : QString());
  item->setData(3, Qt::UserRole, review);
  item->setToolTip(3, "Instances that need review: flagged by the measurement or still unknown");
  QTreeWidgetItem* scene = item->parent();
  if (!scene) return;
  int sum = 0;
  for (int c = 0; c < scene->childCount(); ++c)
    sum += scene->child(c)->data(3, Qt::UserRole).toInt();
  scene->setText(3, sum ? QString::number(sum) : QString());
}

void MainWindow::onBrowserSelection() {
  const auto items = browser_->selectedItems();
  if (items.isEmpty()) return;
  const QPoint idx = items.front()->data(0, Qt::UserRole).toPoint();
  showView(idx.x(), idx.y() < 0 ? 0 : idx.y());
}

void MainWindow::stepView(int step) {
  if (!dataset_ || dataset_->viewCount() == 0) return;
  std::vector<QPoint> all;  // every (scene, view) in order
  int cur = 0;
  for (std::size_t s = 0; s < dataset_->scenes().size(); ++s)
    for (std::size_t v = 0; v < dataset_->scenes()[s].views.size(); ++v) {
      if (int(s) == currentScene_ && int(v) == currentViewIndex_) cur = int(all.size());
      all.emplace_back(int(s), int(v));
    }
  const int n = int(all.size());
  const QPoint p = all[((cur + step) % n + n) % n];
  showView(p.x(), p.y());
}

void MainWindow::stepScene(int step) {
  if (!dataset_ || dataset_->scenes().empty()) return;
  const int n = int(dataset_->scenes().size());
  int s = ((std::max(currentScene_, 0) + step) % n + n) % n;
  for (int tries = 0; tries < n && dataset_->scenes()[s].views.empty(); ++tries)
    s = ((s + step) % n + n) % n;
  if (!dataset_->scenes()[s].views.empty()) showView(s, 0);
}

BundleBuilder::HypothesisInput MainWindow::inputFor(int sceneIndex, int viewIndex) const {
  BundleBuilder::HypothesisInput input;
  input.hypotheses = detection_->hypotheses();
  input.match.minScore = detection_->scoreThreshold();
  input.showRejected = detection_->showRejected();
  if (dataset_ && sceneIndex >= 0 && sceneIndex < int(dataset_->scenes().size()) &&
      viewIndex >= 0 && viewIndex < int(dataset_->scenes()[sceneIndex].views.size())) {
    const int sceneId = dataset_->scenes()[sceneIndex].id;
    const int viewId = dataset_->scenes()[sceneIndex].views[viewIndex].id;
    input.hypothesesVersion = detection_->version(sceneId, viewId);
    input.detections = detection_->breakdown(sceneId, viewId);
  }
  if (document_) {
    // The document lives on the GUI thread: its view of the ground truth is taken here and
    // handed to the worker by value.
    input.instances = document_->instances(sceneIndex, viewIndex);
    for (const auto& key : document_->keys(sceneIndex, viewIndex))
      input.edited.push_back(document_->isEdited(key));
    input.revision = revision_;
  }
  return input;
}

void MainWindow::prefetchNext() {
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
  const JobPtr job = jobs_->start(JobKind::Prefetch, "Preparing the next view", false);
  runJob<bool>(
      this, jobs_, job,
      [builder, input, s, v](Job&) {
        builder->cached(s, v, input);
        return std::make_shared<bool>(true);
      },
      [](const Outcome<bool>&) {
        // A failure is reported when the user actually goes there.
      });
}

void MainWindow::rebuildCurrentView() {
  // Whatever made the view stale (an edit, undo, new hypotheses, a threshold) moves the scores.
  scheduleRescore();
  if (currentScene_ >= 0) showView(currentScene_, currentViewIndex_);
}

void MainWindow::showView(int sceneIndex, int viewIndex) {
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
  const QString what = QString("Loading %1, view %2")
                           .arg(QString::fromStdString(dataset_->scenes()[sceneIndex].name))
                           .arg(dataset_->scenes()[sceneIndex].views[viewIndex].id);
  statusLabel_->setText(what + " …");
  // A newer view load supersedes this one: the user moved on, its view is dropped.
  const JobPtr job = jobs_->start(JobKind::ViewLoad, what, false);
  auto builder = builder_;
  const BundleBuilder::HypothesisInput input = inputFor(sceneIndex, viewIndex);
  auto timer = std::make_shared<QElapsedTimer>();
  timer->start();
  runJob<ViewBundle>(
      this, jobs_, job,
      [builder, input, sceneIndex, viewIndex](Job&) {
        return std::const_pointer_cast<ViewBundle>(builder->cached(sceneIndex, viewIndex, input));
      },
      [this, timer](const Outcome<ViewBundle>& result) {
        if (!result.value) {
          showEmptyView(result.error);
          reportError("Cannot load view: " + result.error);
          return;
        }
        markBrowserItem(QString());
        applyBundle(result.value);
        updateReviewCount();
        const View& v = *bundle_->view;
        statusLabel_->setText(QString("%1 — scene %2, view %3: %4 instances, %5 hypotheses (%6 ms)")
                                  .arg(QString::fromStdString(dataset_->root().string()))
                                  .arg(v.sceneId)
                                  .arg(v.viewId)
                                  .arg(v.instances.size())
                                  .arg(bundle_->hypotheses.size())
                                  .arg(timer->elapsed()));
        Q_EMIT viewShown(bundle_->sceneIndex, bundle_->viewIndex);
        prefetchNext();
      });
}

}  // namespace gts::ui
