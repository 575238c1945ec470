// Main window: project files. A project names the dataset, the loaded results and the last view;
// opening one opens its dataset in the background and, once that is open, restores the rest.
#include <QStatusBar>

#include <QUndoStack>
#include <algorithm>
#include <tuple>

#include "gts/annotate/commands.h"
#include "gts/annotate/document.h"
#include "gts/annotate/history.h"
#include "gts/annotate/project.h"
#include "gts/common/error.h"
#include "gts/dataset/dataset.h"
#include "gts/ui/detection_controller.h"
#include "gts/ui/job_manager.h"
#include "gts/ui/main_window.h"
#include "gts/ui/view_bundle.h"
#include "run_in_background.h"

#include <algorithm>
#include <tuple>
#include "gts/ui/undo_adapter.h"
#include "pending_project.h"
#include "run_in_background.h"

namespace gts::ui {

void MainWindow::resetDocument() {
  // The adapter observes the history, and the history edits the document: tear down in order.
  delete undoAdapter_;
  undoAdapter_ = nullptr;
  history_.reset();
  document_.reset();
  if (!dataset_) return;
  document_ = pending_ ? std::make_shared<AnnotationDocument>(
                             AnnotationDocument::fromProject(dataset_, pending_->project))
                       : std::make_shared<AnnotationDocument>(dataset_);
  history_ = std::make_unique<History>(*document_);
  undoAdapter_ = new UndoAdapter(
      *history_, undoStack_,
      [this] {
        ++revision_;
        rebuildCurrentView();
      },
      this);
  ++revision_;
}

void MainWindow::setSelectedLabel(VisibilityLabel label) {
  if (!document_ || !bundle_ || selectedInstance_ < 0) return;
  const auto keys = document_->keys(bundle_->sceneIndex, bundle_->viewIndex);
  if (selectedInstance_ >= int(keys.size())) return;
  try {
    history_->execute(
        std::make_unique<SetLabelCommand>(keys[selectedInstance_], label, Provenance::Manual));
  } catch (const std::exception& e) {
    reportError("Cannot change the label: " + QString::fromUtf8(e.what()));
  }
}

void MainWindow::applyAutoLabels() {
  if (!document_ || !bundle_) return;
  const auto keys = document_->keys(bundle_->sceneIndex, bundle_->viewIndex);
  std::vector<AutoLabel> labels;
  for (std::size_t i = 0; i < keys.size() && i < bundle_->autoLabel.size(); ++i)
    if (bundle_->autoLabel[i] != VisibilityLabel::Unknown)
      labels.push_back({keys[i], bundle_->autoLabel[i], bundle_->autoFraction[i]});
  try {
    history_->execute(makeAutoLabelCommand(*document_, labels, "automatic visibility"));
  } catch (const std::exception& e) {
    reportError("Cannot apply the automatic labels: " + QString::fromUtf8(e.what()));
  }
}

void MainWindow::selectNextNeedingReview() {
  if (!bundle_) return;
  for (int i = selectedInstance_ + 1; i < int(bundle_->needsReview.size()); ++i)
    if (bundle_->needsReview[i]) {
      selectInstance(i);
      return;
    }
  // None left here: the following views are measured in the background, without showing each
  // (stepping through them flashed every view on the way), and only the one found is shown. A
  // view load the user starts meanwhile supersedes the search.
  struct Target {
    int scene = -1, view = -1, instance = -1;
  };
  std::vector<std::tuple<int, int, BundleBuilder::HypothesisInput>> order;
  const int total = int(dataset_->viewCount());
  int s = bundle_->sceneIndex, v = bundle_->viewIndex;
  for (int n = 0; n < total; ++n) {
    if (++v >= int(dataset_->scenes()[std::size_t(s)].views.size())) {
      v = 0;
      s = (s + 1) % int(dataset_->scenes().size());
      if (dataset_->scenes()[std::size_t(s)].views.empty()) continue;
    }
    order.emplace_back(s, v, inputFor(s, v));  // the document is read here, on this thread
  }
  const JobPtr job =
      jobs_->start(JobKind::ViewLoad, "Looking for the next instance needing review", true);
  auto builder = builder_;
  runJob<Target>(
      this, jobs_, job,
      [builder, order](Job& progress) {
        auto found = std::make_shared<Target>();
        for (std::size_t k = 0; k < order.size(); ++k) {
          progress.throwIfCancelled();
          progress.report(double(k) / double(order.size()), "measuring the following views");
          const auto& [scene, view, input] = order[k];
          std::shared_ptr<const ViewBundle> b;
          try {
            b = builder->cached(scene, view, input);
          } catch (const std::exception&) {
            continue;  // a view that cannot be loaded has nothing to review here
          }
          const auto it = std::find(b->needsReview.begin(), b->needsReview.end(), true);
          if (it != b->needsReview.end()) {
            *found = {scene, view, int(it - b->needsReview.begin())};
            break;
          }
        }
        return found;
      },
      [this](const Outcome<Target>& result) {
        if (!result.value || result.value->scene < 0) {
          if (result.value) showStatus("No instance needs review", 5000);
          return;
        }
        const Target t = *result.value;
        if (bundle_ && t.scene == bundle_->sceneIndex && t.view == bundle_->viewIndex) {
          selectInstance(t.instance);  // round the dataset and back: an earlier one here
          return;
        }
        const auto keys = document_->keys(std::size_t(t.scene), std::size_t(t.view));
        if (t.instance < int(keys.size()))
          selectWhenShown_ = std::make_pair(keys[std::size_t(t.instance)], false);
        showView(t.scene, t.view);
      });
}

void MainWindow::openProject(const QString& file) {
  Project project;
  try {
    project = readProject(file.toStdString());
  } catch (const std::exception& e) {
    reportError("Cannot open project: " + QString::fromUtf8(e.what()));
    Q_EMIT openFailed(QString::fromUtf8(e.what()));
    return;
  }
  // Work autosaved after the project's last save is newer than the project: offer it.
  const QString sidecar = autosaveOf(file);
  if (!sidecar.isEmpty() && errorDialogs_ && offerRecovery(sidecar)) return;
  pending_ = std::make_shared<PendingProject>(PendingProject{file, project});
  openDataset(QString::fromStdString(project.dataset.string()));
}

bool MainWindow::restorePendingProject() {
  if (!pending_) return false;
  const std::shared_ptr<PendingProject> pending = std::move(pending_);
  const Project& p = pending->project;
  projectFile_ = pending->file;
  restoredUnsaved_ = pending->restored;
  setWindowTitle("GT Studio — " + (projectFile_.isEmpty() ? QString("untitled") : projectFile_) +
                 (restoredUnsaved_ ? " (restored, not saved)" : "") + "[*]");
  setWindowModified(hasUnsavedChanges());
  if (p.scoreThreshold) detection_->setScoreThreshold(*p.scoreThreshold);
  if (!p.modelsFolder.empty())
    detection_->setModelsFolder(QString::fromStdString(p.modelsFolder.string()));
  for (const auto& f : p.resultFiles)
    detection_->importResults(QString::fromStdString(f.string()));
  const bool viewValid = p.sceneIndex >= 0 && p.sceneIndex < int(dataset_->scenes().size()) &&
                         p.viewIndex >= 0 &&
                         p.viewIndex < int(dataset_->scenes()[p.sceneIndex].views.size());
  if (viewValid)
    showView(p.sceneIndex, p.viewIndex);
  else if (dataset_->viewCount() > 0)
    stepView(0);
  Q_EMIT projectOpened(projectFile_);
  return true;
}

Project MainWindow::currentProject() const {
  Project p;
  p.dataset = dataset_->root();
  if (document_) document_->storeIn(p);  // the corrections travel with the project
  for (const QString& r : detection_->resultFiles())
    p.resultFiles.push_back(r.toStdString());
  if (detection_->scoreThreshold() > -1e299) p.scoreThreshold = detection_->scoreThreshold();
  if (detection_->hasChosenModelsFolder())
    p.modelsFolder = detection_->modelsFolder().toStdString();
  p.sceneIndex = currentScene_;
  p.viewIndex = currentViewIndex_;
  return p;
}

bool MainWindow::saveProject(const QString& file) {
  if (!dataset_) {
    reportError("Nothing to save: open a dataset first");
    return false;
  }
  // A detection run not yet in a file is written beside the project, which then names it.
  if (!detection_->storeWithProject(file)) return false;
  try {
    writeProject(file.toStdString(), currentProject());
  } catch (const std::exception& e) {
    reportError("Cannot save project: " + QString::fromUtf8(e.what()));
    return false;
  }
  discardAutosave();  // the project now holds the work; the old sidecar is obsolete
  projectFile_ = file;
  restoredUnsaved_ = false;
  if (history_) history_->setClean();
  undoStack_->setClean();
  setWindowTitle("GT Studio — " + projectFile_ + "[*]");
  setWindowModified(hasUnsavedChanges());
  statusBar()->showMessage("Saved " + file, 5000);
  return true;
}

}  // namespace gts::ui
