// Project files, the File menu's open and save entries, and the question before unsaved work
// would be lost (project_controller.h).
#include "gts/ui/project_controller.h"

#include <QAction>
#include <QFileDialog>
#include <QLockFile>
#include <QMainWindow>
#include <QMenu>
#include <QMessageBox>
#include <QPushButton>
#include <QSettings>
#include <QTimer>
#include <QUndoStack>

#include "gts/annotate/document.h"
#include "gts/annotate/project.h"
#include "gts/dataset/dataset.h"
#include "gts/ui/annotation_controller.h"
#include "gts/ui/detection_controller.h"
#include "gts/ui/navigation_controller.h"
#include "gts/ui/window_context.h"
#include "menu_action.h"
#include "pending_project.h"

namespace gts::ui {

namespace {
constexpr const char* kProjects = "GT Studio projects (*.gtsproj)";
}  // namespace

ProjectController::ProjectController(WindowContext& context, NavigationController& navigation,
                                     AnnotationController& annotation,
                                     DetectionController& detection, QMainWindow* window)
    : QObject(window),
      context_(context),
      navigation_(navigation),
      annotation_(annotation),
      detection_(detection),
      window_(window) {
  // The title's "[*]" shows "*" while there are edits the project file does not hold.
  connect(annotation_.undoStack(), &QUndoStack::cleanChanged, this,
          [this] { window_->setWindowModified(hasUnsavedChanges()); });
  autosaveTimer_ = new QTimer(this);
  autosaveTimer_->setInterval(30000);
  connect(autosaveTimer_, &QTimer::timeout, this, &ProjectController::autosaveIfChanged);
  autosaveTimer_->start();
  // Every view change is a moment to autosave, too: a natural pause in the work.
  connect(&navigation_, &NavigationController::viewShown, this,
          &ProjectController::autosaveIfChanged);
}

ProjectController::~ProjectController() = default;

void ProjectController::addActions(QMenu* file) {
  connect(addMenuAction(file, "actionOpenDataset", "&Open dataset…", QKeySequence::Open),
          &QAction::triggered, this, [this] {
            if (!confirmDiscard()) return;
            const QString dir = QFileDialog::getExistingDirectory(
                window_, "Open dataset (Willow/Challenge, BOP or a folder of PCD files)");
            if (!dir.isEmpty()) navigation_.openDataset(dir);
          });
  recentMenu_ = file->addMenu("Open &recent");
  file->addSeparator();
  connect(
      addMenuAction(file, "actionOpenProject", "Open &project…", Qt::CTRL | Qt::SHIFT | Qt::Key_O),
      &QAction::triggered, this, [this] {
        if (!confirmDiscard()) return;
        const QString f = QFileDialog::getOpenFileName(window_, "Open project", {}, kProjects);
        if (!f.isEmpty()) openProject(f);
      });
  auto saveAs = [this] {
    QString f = QFileDialog::getSaveFileName(window_, "Save project as", projectFile_, kProjects);
    if (f.isEmpty()) return;
    if (!f.endsWith(".gtsproj")) f += ".gtsproj";
    saveProject(f);
  };
  connect(addMenuAction(file, "actionSaveProject", "&Save project", QKeySequence::Save),
          &QAction::triggered, this, [this, saveAs] {
            if (projectFile_.isEmpty())
              saveAs();
            else
              saveProject(projectFile_);
          });
  connect(addMenuAction(file, "actionSaveProjectAs", "Save project &as…", QKeySequence::SaveAs),
          &QAction::triggered, this, saveAs);
  file->addSeparator();
  // A folder of PCD clouds has no objects: a folder of meshes gives it some, to annotate real
  // clouds from scratch (Edit -> Add instance) and export them.
  connect(addMenuAction(file, "actionAttachModels", "Attach &models…", {}), &QAction::triggered,
          this, [this] {
            const QString dir = QFileDialog::getExistingDirectory(
                window_, "Attach models: a folder of meshes (.ply / .obj), one object each");
            if (!dir.isEmpty()) attachModels(dir);
          });
  refreshRecentMenu();
}

void ProjectController::addRecent(const QString& path) {
  QSettings settings;
  QStringList recent = settings.value("recentDatasets").toStringList();
  recent.removeAll(path);
  recent.prepend(path);
  while (recent.size() > 10)
    recent.removeLast();
  settings.setValue("recentDatasets", recent);
  refreshRecentMenu();
}

void ProjectController::refreshRecentMenu() {
  if (!recentMenu_) return;
  recentMenu_->clear();
  const QStringList recent = QSettings().value("recentDatasets").toStringList();
  for (const QString& path : recent)
    connect(recentMenu_->addAction(path), &QAction::triggered, this, [this, path] {
      if (confirmDiscard()) navigation_.openDataset(path);
    });
  recentMenu_->setEnabled(!recent.isEmpty());
}

bool ProjectController::hasUnsavedChanges() const {
  return annotation_.document() && (!annotation_.undoStack()->isClean() || restoredUnsaved_);
}

void ProjectController::updateTitle(const QString& what) {
  window_->setWindowTitle("GT Studio — " + what + "[*]");
  window_->setWindowModified(hasUnsavedChanges());
}

bool ProjectController::confirmDiscard() {
  if (!hasUnsavedChanges() || !context_.dialogsEnabled()) return true;
  QMessageBox box(QMessageBox::Question, "Unsaved corrections",
                  "The corrections have unsaved changes. Save them to the project first?",
                  QMessageBox::Save | QMessageBox::Discard | QMessageBox::Cancel, window_);
  box.setDefaultButton(QMessageBox::Save);
  // Every answer by key: Alt+S, Alt+D, Esc (Qt's own Discard button has no mnemonic).
  box.button(QMessageBox::Save)->setText("&Save");
  box.button(QMessageBox::Discard)->setText("&Discard");
  box.button(QMessageBox::Cancel)->setText("Cancel");
  const auto answer = QMessageBox::StandardButton(box.exec());
  if (answer == QMessageBox::Cancel) return false;
  if (answer == QMessageBox::Discard) {
    discardAutosave();  // discarded work is not to be offered as a crash's
    return true;
  }
  QString file = projectFile_;
  if (file.isEmpty()) file = QFileDialog::getSaveFileName(window_, "Save project", {}, kProjects);
  return !file.isEmpty() && saveProject(file);
}

void ProjectController::openProject(const QString& file) {
  Project project;
  try {
    project = readProject(file.toStdString());
  } catch (const std::exception& e) {
    context_.reportError("Cannot open project: " + QString::fromUtf8(e.what()));
    Q_EMIT openFailed(QString::fromUtf8(e.what()));
    return;
  }
  // Work autosaved after the project's last save is newer than the project: offer it.
  const QString sidecar = autosaveOf(file);
  if (!sidecar.isEmpty() && context_.dialogsEnabled() && offerRecovery(sidecar)) return;
  pending_ = std::make_shared<PendingProject>(PendingProject{file, project});
  navigation_.openDataset(QString::fromStdString(project.dataset.string()),
                          QString::fromStdString(project.attachedModels.string()));
}

bool ProjectController::attachModels(const QString& folder) {
  const auto& dataset = navigation_.dataset();
  if (!dataset) {
    context_.reportError("Nothing to attach models to: open a folder of PCD clouds first");
    return false;
  }
  if (dataset->format() != "pcd") {
    context_.reportError(
        "Cannot attach models: " + QString::fromStdString(dataset->root().string()) + " is a " +
        QString::fromStdString(dataset->format()) + " dataset, which has models of its own");
    return false;
  }
  // The work is reopened with the models, its corrections carried over (a project being
  // opened, as for an autosave): nothing is lost, and the attachment is an unsaved change.
  Project project = currentProject();
  project.attachedModels = folder.toStdString();
  auto pending = std::make_shared<PendingProject>(PendingProject{projectFile_, project, true});
  pending->attaching = true;
  pending_ = std::move(pending);
  navigation_.openDataset(QString::fromStdString(dataset->root().string()), folder);
  return true;
}

const Project* ProjectController::datasetReplaced(const QString& path) {
  // The previous work is replaced: its sidecar is obsolete (the user was asked to save), and a
  // plain dataset belongs to no project until it is saved as one.
  discardAutosave();
  if (!pending_) {
    projectFile_.clear();
    restoredUnsaved_ = false;
  }
  addRecent(path);
  return pending_ ? &pending_->project : nullptr;
}

void ProjectController::dropPending() {
  pending_.reset();
}

bool ProjectController::restorePending(const QString& path) {
  if (!pending_) {
    updateTitle(path);
    return false;
  }
  const std::shared_ptr<PendingProject> pending = std::move(pending_);
  const Project& p = pending->project;
  projectFile_ = pending->file;
  restoredUnsaved_ = pending->restored;
  updateTitle((projectFile_.isEmpty() ? QString("untitled") : projectFile_) +
              (restoredUnsaved_ && !pending->attaching ? " (restored, not saved)" : ""));
  if (p.scoreThreshold) detection_.setScoreThreshold(*p.scoreThreshold);
  if (!p.modelsFolder.empty())
    detection_.setModelsFolder(QString::fromStdString(p.modelsFolder.string()));
  for (const auto& f : p.resultFiles)
    detection_.importResults(QString::fromStdString(f.string()));
  const Dataset& dataset = *navigation_.dataset();
  const bool viewValid = p.sceneIndex >= 0 && p.sceneIndex < int(dataset.scenes().size()) &&
                         p.viewIndex >= 0 &&
                         p.viewIndex < int(dataset.scenes()[p.sceneIndex].views.size());
  if (viewValid)
    navigation_.showView(p.sceneIndex, p.viewIndex);
  else if (dataset.viewCount() > 0)
    navigation_.stepView(0);
  Q_EMIT projectOpened(projectFile_);
  return true;
}

Project ProjectController::currentProject() const {
  Project p;
  p.dataset = navigation_.dataset()->root();
  if (const AnnotationDocument* document = annotation_.document())
    document->storeIn(p);  // the corrections travel with the project
  for (const QString& r : detection_.resultFiles())
    p.resultFiles.push_back(r.toStdString());
  if (detection_.scoreThreshold() > -1e299) p.scoreThreshold = detection_.scoreThreshold();
  if (detection_.hasChosenModelsFolder()) p.modelsFolder = detection_.modelsFolder().toStdString();
  p.attachedModels = navigation_.attachedModels().toStdString();
  p.sceneIndex = navigation_.currentScene();
  p.viewIndex = navigation_.currentViewIndex();
  return p;
}

bool ProjectController::saveProject(const QString& file) {
  if (!navigation_.dataset()) {
    context_.reportError("Nothing to save: open a dataset first");
    return false;
  }
  // A detection run not yet in a file is written beside the project, which then names it.
  if (!detection_.storeWithProject(file)) return false;
  try {
    writeProject(file.toStdString(), currentProject());
  } catch (const std::exception& e) {
    context_.reportError("Cannot save project: " + QString::fromUtf8(e.what()));
    return false;
  }
  discardAutosave();  // the project now holds the work; the old sidecar is obsolete
  projectFile_ = file;
  restoredUnsaved_ = false;
  annotation_.markSaved();
  updateTitle(projectFile_);
  context_.showStatus("Saved " + file, 5000);
  return true;
}

}  // namespace gts::ui
