#pragma once
// Project files and the safety of the user's work: File -> Open dataset / Open recent / Open
// project / Save project (as), the window's title (with "*" while there are unsaved changes),
// the question before unsaved corrections would be lost, and autosave with crash recovery
// (project_autosave.cpp says how). A project names the dataset, its corrections, the results
// and the last view; opening one opens its dataset and, once that is open, restores the rest.
#include <QObject>
#include <QString>
#include <memory>

class QLockFile;
class QMainWindow;
class QMenu;
class QTimer;

namespace gts {
struct Project;
namespace ui {

class AnnotationController;
class DetectionController;
class NavigationController;
class WindowContext;
struct PendingProject;

class ProjectController : public QObject {
  Q_OBJECT
 public:
  // `window` carries the title and parents the dialogs.
  ProjectController(WindowContext& context, NavigationController& navigation,
                    AnnotationController& annotation, DetectionController& detection,
                    QMainWindow* window);
  ~ProjectController() override;

  // Open dataset, Open recent, Open project, Save project, Save project as, Attach models.
  void addActions(QMenu* file);

  // Reads `file` and opens its dataset; projectOpened or openFailed follows.
  void openProject(const QString& file);
  // Writes atomically; false (with the error reported) when it fails.
  bool saveProject(const QString& file);
  QString projectFile() const { return projectFile_; }
  bool hasUnsavedChanges() const;
  // Reopens the open folder of PCD clouds with the meshes of `folder` as its objects (File ->
  // Attach models), the corrections carried over; projectOpened or openFailed follows. False
  // (error reported) when no such dataset is open.
  bool attachModels(const QString& folder);
  // Asks to save unsaved changes before they would be lost; false when the user cancels.
  bool confirmDiscard();

  // The dataset opened replaces the work: the project it belongs to (if one is being opened)
  // gives the corrections to start from - null for a plain dataset.
  const Project* datasetReplaced(const QString& path);
  // Once the dataset at `path` is open: the project's results and view; false when no project
  // was being opened (the title then names the dataset).
  bool restorePending(const QString& path);
  void dropPending();  // the dataset failed to open: its project must not attach to the next

  // --- Autosave and crash recovery (project_autosave.cpp) -----------------------------------
  void setAutosaveInterval(int ms);
  int autosaveInterval() const;
  QString autosaveFile() const;
  bool autosaveNow();
  void autosaveIfChanged();
  // This session's sidecar goes: the work was saved, discarded, or the window closes normally.
  void discardAutosave();
  static QString recoverableAutosave();
  static QString autosaveOf(const QString& projectFile);
  bool restoreAutosave(const QString& file);
  bool offerRecovery(const QString& file);

 Q_SIGNALS:
  void projectOpened(const QString& file);
  void openFailed(const QString& error);
  void autosaved(const QString& file);

 private:
  Project currentProject() const;
  void updateTitle(const QString& what);  // what the window shows: the project or dataset
  void releaseAutosave();
  void addRecent(const QString& path);
  void refreshRecentMenu();

  WindowContext& context_;
  NavigationController& navigation_;
  AnnotationController& annotation_;
  DetectionController& detection_;
  QMainWindow* window_;
  QMenu* recentMenu_ = nullptr;
  QString projectFile_;
  std::shared_ptr<PendingProject> pending_;  // a project whose dataset is being opened
  bool restoredUnsaved_ = false;  // the corrections came from an autosave and are not saved
  QTimer* autosaveTimer_ = nullptr;
  QString lastAutosave_;                     // the sidecar this session writes (or restored from)
  std::unique_ptr<QLockFile> autosaveLock_;  // held while lastAutosave_ is this session's
  long autosavedRevision_ = 0;               // the revision when it was written
};

}  // namespace ui
}  // namespace gts
