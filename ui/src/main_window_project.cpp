// Main window: project files. A project names the dataset, the loaded results and the last view;
// opening one opens its dataset in the background and, once that is open, restores the rest.
#include <QStatusBar>

#include <QUndoStack>

#include "gts/annotate/commands.h"
#include "gts/annotate/document.h"
#include "gts/annotate/history.h"
#include "gts/annotate/project.h"
#include "gts/common/error.h"
#include "gts/dataset/dataset.h"
#include "gts/ui/detection_controller.h"
#include "gts/ui/main_window.h"
#include "gts/ui/undo_adapter.h"
#include "pending_project.h"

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
      reviewSearchLeft_ = 0;
      return;
    }
  // None left here: look through the following views as they are shown (see viewShown).
  reviewSearchLeft_ = dataset_ ? int(dataset_->viewCount()) : 0;
  if (reviewSearchLeft_ > 0) stepView(+1);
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
