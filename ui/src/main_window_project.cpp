// Main window: project files. A project names the dataset, the loaded results and the last view;
// opening one opens its dataset in the background and, once that is open, restores the rest.
#include <QStatusBar>

#include "gts/annotate/project.h"
#include "gts/common/error.h"
#include "gts/dataset/dataset.h"
#include "gts/ui/main_window.h"

namespace gts::ui {

struct PendingProject {
  QString file;
  Project project;
};

void MainWindow::openProject(const QString& file) {
  Project project;
  try {
    project = readProject(file.toStdString());
  } catch (const Error& e) {
    reportError("Cannot open project: " + QString::fromUtf8(e.what()));
    Q_EMIT openFailed(QString::fromUtf8(e.what()));
    return;
  }
  pending_ = std::make_shared<PendingProject>(PendingProject{file, project});
  openDataset(QString::fromStdString(project.dataset.string()));
}

bool MainWindow::restorePendingProject() {
  if (!pending_) return false;
  const std::shared_ptr<PendingProject> pending = std::move(pending_);
  const Project& p = pending->project;
  projectFile_ = pending->file;
  setWindowTitle("GT Studio — " + projectFile_);
  if (p.scoreThreshold) scoreThreshold_ = *p.scoreThreshold;
  for (const auto& f : p.resultFiles)
    importResults(QString::fromStdString(f.string()));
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

bool MainWindow::saveProject(const QString& file) {
  if (!dataset_) {
    reportError("Nothing to save: open a dataset first");
    return false;
  }
  Project p;
  p.dataset = dataset_->root();
  for (const QString& r : resultFiles_)
    p.resultFiles.push_back(r.toStdString());
  if (scoreThreshold_ > -1e299) p.scoreThreshold = scoreThreshold_;
  p.sceneIndex = currentScene_;
  p.viewIndex = currentViewIndex_;
  try {
    writeProject(file.toStdString(), p);
  } catch (const Error& e) {
    reportError("Cannot save project: " + QString::fromUtf8(e.what()));
    return false;
  }
  projectFile_ = file;
  setWindowTitle("GT Studio — " + projectFile_);
  statusBar()->showMessage("Saved " + file, 5000);
  return true;
}

}  // namespace gts::ui
