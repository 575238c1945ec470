// Main window: autosave and crash recovery.
//
// While the corrections differ from what was last saved, the window writes them (a whole
// project, atomically) to an autosave sidecar every autosaveInterval() and on every view change:
// beside the project as `<project>.autosave`, or, before the work has a project file, in the
// application's data folder. QSettings remembers which sidecar this session writes; a clean exit
// or a save removes both, so a sidecar still named there at the next start means the last
// session died (crash, kill, power) and its work can be restored.
#include <QCryptographicHash>
#include <QDateTime>
#include <QDir>
#include <QFileInfo>
#include <QMessageBox>
#include <QSettings>
#include <QStandardPaths>
#include <QStatusBar>
#include <QTimer>
#include <QUndoStack>

#include "gts/annotate/document.h"
#include "gts/annotate/project.h"
#include "gts/common/error.h"
#include "gts/dataset/dataset.h"
#include "gts/ui/main_window.h"
#include "pending_project.h"

namespace gts::ui {

namespace {
constexpr const char* kSessionKey = "session/autosave";
constexpr const char* kSuffix = ".autosave";

QString untitledFolder() {
  return QStandardPaths::writableLocation(QStandardPaths::AppDataLocation) + "/autosave";
}
}  // namespace

void MainWindow::setAutosaveInterval(int ms) {
  autosaveTimer_->setInterval(ms);
  autosaveTimer_->start();
}

int MainWindow::autosaveInterval() const {
  return autosaveTimer_->interval();
}

bool MainWindow::hasUnsavedChanges() const {
  return document_ && (!undoStack_->isClean() || restoredUnsaved_);
}

QString MainWindow::autosaveFile() const {
  if (!dataset_) return {};
  if (!projectFile_.isEmpty()) return projectFile_ + kSuffix;
  // One sidecar per dataset, so two windows on different datasets do not share one.
  const QByteArray root = QByteArray::fromStdString(dataset_->root().string());
  const QString hash = QCryptographicHash::hash(root, QCryptographicHash::Sha1).toHex().left(12);
  return untitledFolder() + "/untitled-" + hash + ".gtsproj" + kSuffix;
}

bool MainWindow::autosaveNow() {
  if (!hasUnsavedChanges()) {
    // Back at the saved state (say, after undo): nothing to recover any more.
    discardAutosave();
    return false;
  }
  const QString file = autosaveFile();
  QDir().mkpath(QFileInfo(file).absolutePath());
  try {
    writeProject(file.toStdString(), currentProject());
  } catch (const Error& e) {
    // Autosave failing must not interrupt the user's work; say it once in the status bar.
    statusBar()->showMessage("Autosave failed: " + QString::fromUtf8(e.what()), 10000);
    return false;
  }
  if (!lastAutosave_.isEmpty() && lastAutosave_ != file) QFile::remove(lastAutosave_);
  lastAutosave_ = file;
  autosavedRevision_ = revision_;
  QSettings().setValue(kSessionKey, file);
  Q_EMIT autosaved(file);
  return true;
}

void MainWindow::autosaveIfChanged() {
  if (revision_ != autosavedRevision_) autosaveNow();
}

void MainWindow::discardAutosave() {
  if (!lastAutosave_.isEmpty()) QFile::remove(lastAutosave_);
  lastAutosave_.clear();
  autosavedRevision_ = revision_;
  QSettings settings;
  settings.remove(kSessionKey);
}

QString MainWindow::recoverableAutosave() {
  const QString file = QSettings().value(kSessionKey).toString();
  return !file.isEmpty() && QFileInfo::exists(file) ? file : QString();
}

QString MainWindow::autosaveOf(const QString& projectFile) {
  const QString sidecar = projectFile + kSuffix;
  const QFileInfo a(sidecar), p(projectFile);
  // A sidecar older than the project was overtaken by a later save.
  return a.exists() && (!p.exists() || a.lastModified() >= p.lastModified()) ? sidecar : QString();
}

bool MainWindow::restoreAutosave(const QString& file) {
  Project project;
  try {
    project = readProject(file.toStdString());
  } catch (const Error& e) {
    reportError("Cannot restore the autosave: " + QString::fromUtf8(e.what()));
    return false;
  }
  // A sidecar beside a project restores into that project; an untitled one stays untitled.
  QString owner;
  if (file.endsWith(kSuffix) && !file.startsWith(untitledFolder()))
    owner = file.left(file.size() - int(qstrlen(kSuffix)));
  pending_ = std::make_shared<PendingProject>(PendingProject{owner, project, true});
  lastAutosave_ = file;  // kept until the restored work is saved or discarded
  QSettings().setValue(kSessionKey, file);
  openDataset(QString::fromStdString(project.dataset.string()));
  return true;
}

bool MainWindow::offerRecovery(const QString& file) {
  if (file.isEmpty()) return false;
  const QFileInfo info(file);
  const auto answer = QMessageBox::question(
      this, "Restore unsaved work?",
      QString("GT Studio did not close normally. Corrections autosaved at %1 were not saved:\n%2"
              "\n\nRestore them?")
          .arg(info.lastModified().toString("yyyy-MM-dd hh:mm:ss"), file),
      QMessageBox::Yes | QMessageBox::No, QMessageBox::Yes);
  if (answer == QMessageBox::Yes) return restoreAutosave(file);
  QFile::remove(file);
  QSettings().remove(kSessionKey);
  return false;
}

}  // namespace gts::ui
