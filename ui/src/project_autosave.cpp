// Autosave and crash recovery (project_controller.h).
//
// While the corrections differ from what was last saved, the window writes them (a whole
// project, atomically) to an autosave sidecar every autosaveInterval() and on every view change:
// beside the project as `<project>.autosave`, or, before the work has a project file, in the
// application's data folder. The writing process holds a lock file beside its sidecar
// (QLockFile, `<sidecar>.lock`) for as long as it lives, and QSettings lists the sidecars of all
// sessions; a clean exit or a save removes this session's sidecar and entry. So a listed sidecar
// whose lock is free (its process is gone) means a session died - crash, kill, power - and its
// work can be restored, while the sidecar of another GT Studio still running is left alone; a
// second window on the same project or dataset writes a sidecar of its own (`-<pid>`).
#include <QCoreApplication>
#include <QCryptographicHash>
#include <QDateTime>
#include <QDir>
#include <QFileInfo>
#include <QLockFile>
#include <QMainWindow>
#include <QMessageBox>
#include <QSettings>
#include <QStandardPaths>
#include <QTimer>
#include <QUndoStack>

#include "gts/annotate/document.h"
#include "gts/annotate/project.h"
#include "gts/common/error.h"
#include "gts/dataset/dataset.h"
#include "gts/ui/annotation_controller.h"
#include "gts/ui/navigation_controller.h"
#include "gts/ui/project_controller.h"
#include "gts/ui/window_context.h"
#include "pending_project.h"

namespace gts::ui {

namespace {
constexpr const char* kSessionKey = "session/autosaves";
constexpr const char* kSuffix = ".autosave";

// ~/.local/share/gtstudio/autosave, beside the demo dataset (~/.local/share/gtstudio/demo) and
// where the README says (the per-application data folder would nest gtstudio/gtstudio/).
QString untitledFolder() {
  return QStandardPaths::writableLocation(QStandardPaths::GenericDataLocation) +
         "/gtstudio/autosave";
}

// Whether a live process (this one included) holds `sidecar`'s lock. A lock left by a process
// that is gone is stale: QLockFile recognises it by its PID and takes it over.
bool heldByALiveProcess(const QString& sidecar) {
  QLockFile probe(sidecar + ".lock");
  probe.setStaleLockTime(0);  // stale only when its process is gone, however old
  if (!probe.tryLock(0)) return true;
  probe.unlock();
  return false;
}

QStringList listedSidecars() {
  return QSettings().value(kSessionKey).toStringList();
}

void setListed(const QString& sidecar, bool listed) {
  QSettings settings;
  QStringList all = settings.value(kSessionKey).toStringList();
  all.removeAll(sidecar);
  if (listed) all.append(sidecar);
  if (all.isEmpty())
    settings.remove(kSessionKey);
  else
    settings.setValue(kSessionKey, all);
}
}  // namespace

void ProjectController::setAutosaveInterval(int ms) {
  autosaveTimer_->setInterval(ms);
  autosaveTimer_->start();
}

int ProjectController::autosaveInterval() const {
  return autosaveTimer_->interval();
}

QString ProjectController::autosaveFile() const {
  const auto& dataset = navigation_.dataset();
  if (!dataset) return {};
  QString file = projectFile_ + kSuffix;
  if (projectFile_.isEmpty()) {
    // One sidecar per dataset, so work on different datasets never shares one.
    const QByteArray root = QByteArray::fromStdString(dataset->root().string());
    const QString hash = QCryptographicHash::hash(root, QCryptographicHash::Sha1).toHex().left(12);
    file = untitledFolder() + "/untitled-" + hash + ".gtsproj" + kSuffix;
  }
  // The one this session holds already; else the usual name, unless that file is another
  // session's - a GT Studio still running, or one that died and whose work has not been offered
  // yet: then one of this process's own, so neither is overwritten.
  if (autosaveLock_ && lastAutosave_.startsWith(file)) return lastAutosave_;
  if (QFileInfo::exists(file) || heldByALiveProcess(file))
    file += "-" + QString::number(QCoreApplication::applicationPid());
  return file;
}

bool ProjectController::autosaveNow() {
  if (!hasUnsavedChanges()) {
    // Back at the saved state (say, after undo): nothing to recover any more.
    discardAutosave();
    return false;
  }
  const QString file = autosaveFile();
  QDir().mkpath(QFileInfo(file).absolutePath());
  if (file != lastAutosave_ || !autosaveLock_) {
    releaseAutosave();
    auto lock = std::make_unique<QLockFile>(file + ".lock");
    lock->setStaleLockTime(0);
    if (!lock->tryLock(0)) {
      context_.showStatus("Autosave failed: " + file + " is locked", 10000);
      return false;
    }
    autosaveLock_ = std::move(lock);
  }
  try {
    writeProject(file.toStdString(), currentProject());
  } catch (const std::exception& e) {
    // Autosave failing must not interrupt the user's work; say it once in the status bar.
    context_.showStatus("Autosave failed: " + QString::fromUtf8(e.what()), 10000);
    return false;
  }
  lastAutosave_ = file;
  autosavedRevision_ = annotation_.revision();
  setListed(file, true);
  Q_EMIT autosaved(file);
  return true;
}

void ProjectController::autosaveIfChanged() {
  if (annotation_.revision() != autosavedRevision_) autosaveNow();
}

void ProjectController::releaseAutosave() {
  // This session's sidecar (and its lock and list entry) goes: removed, not left for recovery.
  if (!lastAutosave_.isEmpty()) {
    QFile::remove(lastAutosave_);
    setListed(lastAutosave_, false);
  }
  autosaveLock_.reset();  // unlocks and removes the lock file
  lastAutosave_.clear();
}

void ProjectController::discardAutosave() {
  releaseAutosave();
  autosavedRevision_ = annotation_.revision();
}

QString ProjectController::recoverableAutosave() {
  for (const QString& file : listedSidecars()) {
    if (!QFileInfo::exists(file)) {
      setListed(file, false);  // restored or removed by hand meanwhile
      continue;
    }
    if (!heldByALiveProcess(file)) return file;
  }
  return {};
}

QString ProjectController::autosaveOf(const QString& projectFile) {
  const QString sidecar = projectFile + kSuffix;
  const QFileInfo a(sidecar), p(projectFile);
  // A sidecar older than the project was overtaken by a later save; one another running GT
  // Studio writes is that session's work, not a crash's.
  return a.exists() && (!p.exists() || a.lastModified() >= p.lastModified()) &&
                 !heldByALiveProcess(sidecar)
             ? sidecar
             : QString();
}

bool ProjectController::restoreAutosave(const QString& file) {
  Project project;
  try {
    project = readProject(file.toStdString());
  } catch (const std::exception& e) {
    context_.reportError("Cannot restore the autosave: " + QString::fromUtf8(e.what()));
    return false;
  }
  // A sidecar beside a project restores into that project; an untitled one stays untitled.
  QString owner;
  if (file.endsWith(kSuffix) && !file.startsWith(untitledFolder()))
    owner = file.left(file.size() - int(qstrlen(kSuffix)));
  pending_ = std::make_shared<PendingProject>(PendingProject{owner, project, true});
  // The restored sidecar becomes this session's: locked, and kept until the work is saved or
  // discarded (the previous one of this session, if any, is released first).
  releaseAutosave();
  auto lock = std::make_unique<QLockFile>(file + ".lock");
  lock->setStaleLockTime(0);
  if (!lock->tryLock(0)) {
    pending_.reset();
    context_.reportError("Cannot restore " + file + ": another GT Studio that is running owns it");
    return false;
  }
  autosaveLock_ = std::move(lock);
  lastAutosave_ = file;
  setListed(file, true);
  navigation_.openDataset(QString::fromStdString(project.dataset.string()),
                          QString::fromStdString(project.attachedModels.string()));
  return true;
}

bool ProjectController::offerRecovery(const QString& file) {
  if (file.isEmpty()) return false;
  const QFileInfo info(file);
  const auto answer = QMessageBox::question(
      window_, "Restore unsaved work?",
      QString("GT Studio did not close normally. Corrections autosaved at %1 were not saved:\n%2"
              "\n\nRestore them?")
          .arg(info.lastModified().toString("yyyy-MM-dd hh:mm:ss"), file),
      QMessageBox::Yes | QMessageBox::No, QMessageBox::Yes);
  if (answer == QMessageBox::Yes) return restoreAutosave(file);
  QFile::remove(file);
  QFile::remove(file + ".lock");
  setListed(file, false);
  return false;
}

}  // namespace gts::ui
