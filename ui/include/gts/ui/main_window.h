#pragma once
// GT Studio's main window: dataset browser, instances, properties and hypotheses docks around a
// 3D view and a 2D image view with synchronised selection. Datasets, views, result files,
// exports, labels and scores are background jobs of one JobManager (its rules say which
// supersede or refuse which); the result of a superseded job is dropped.
#include <QElapsedTimer>
#include <QMainWindow>
#include <QString>
#include <memory>

#include <Eigen/Geometry>
#include <optional>
#include <tuple>

#include "gts/annotate/keys.h"
#include "gts/dataset/types.h"
#include "gts/ui/bundle_builder.h"
#include "gts/ui/window_context.h"

class QAction;
class QLabel;
class QLockFile;
class QMenu;
class QProgressBar;
class QPushButton;
class QSplitter;
class QTabWidget;
class QTimer;
class QTreeWidget;
class QTreeWidgetItem;
class QUndoStack;

namespace gts {
class AnnotationDocument;
class Command;
class History;
class Dataset;
class HypothesisSet;
struct View;
struct DatasetSummary;
struct Project;
namespace ui {

class CloudView;
class DetectionBreakdown;
class DetectionController;
class JobManager;
class JobsBar;
class Job;
class HypothesisTable;
class ImageView;
class InstanceTable;
class PropertiesPanel;
class ScorePanel;
struct ViewBundle;

class MainWindow : public QMainWindow, private WindowContext {
  Q_OBJECT
 public:
  explicit MainWindow(QWidget* parent = nullptr);
  ~MainWindow() override;

  // Starts opening `path` in the background (File -> Open dataset uses this); datasetOpened or
  // openFailed follows.
  void openDataset(const QString& path);
  // Starts importing a BOP results file (Detection -> Import results uses this);
  // hypothesesImported or importFailed follows.
  void importResults(const QString& file);
  // Opens a project: its dataset, results and last view (File -> Open project uses this);
  // projectOpened or openFailed follows. Saving writes atomically; false (with the error
  // reported) when it fails.
  void openProject(const QString& file);
  bool saveProject(const QString& file);
  QString projectFile() const { return projectFile_; }
  // Whether the corrections differ from the last save (or were restored and not yet saved).
  bool hasUnsavedChanges() const;

  // --- Autosave and crash recovery (main_window_autosave.cpp) ---------------------------------
  // While there are unsaved changes, the project is written to an autosave sidecar every
  // interval (30 s) and on every view change; a save or a clean close removes it.
  void setAutosaveInterval(int ms);
  int autosaveInterval() const;
  // Where the current work autosaves: `<project>.autosave`, or for work without a project file
  // a per-dataset file in the application's data folder.
  QString autosaveFile() const;
  // Writes the sidecar now when there are unsaved changes (else removes it); true if written.
  bool autosaveNow();
  // The sidecar a previous session left behind (it did not close normally), or empty.
  static QString recoverableAutosave();
  // The autosave beside `projectFile` when it is newer than the project, or empty.
  static QString autosaveOf(const QString& projectFile);
  // Opens the autosaved work (its dataset, corrections and view) as unsaved changes of the
  // project it belongs to; projectOpened follows. False (error reported) when unreadable.
  bool restoreAutosave(const QString& file);
  // Asks whether to restore `file` (Yes restores, No deletes it); false when nothing restored.
  bool offerRecovery(const QString& file);

  // Writes the open dataset to `folder` in `format` ("bop" or "willow") in the background
  // (File -> Export uses this); exported or exportFailed follows. Refuses a non-empty folder
  // unless `force`.
  void exportDataset(const QString& format, const QString& folder, bool force);
  // Exports the corrected ground truth (gts/export: willow/, willow-vis/, willow-20/ when
  // `willow`, bop/ when `bop`, changes.md / changes.csv) to `folder` in the background;
  // exported or exportFailed follows. The default of File -> Export.
  void exportCorrected(const QString& folder, bool willow, bool bop, bool force);

  // Selects (and loads in the background) the view at the given indices; viewShown follows.
  void showView(int sceneIndex, int viewIndex);
  // Selects a ground-truth instance of the current view in every view and dock (-1: none).
  void selectInstance(int index);
  void selectHypothesis(int index);
  // Sets the selected instance's visibility label as a manual, undoable edit (keys 1-4).
  void setSelectedLabel(VisibilityLabel label);
  // Applies the automatic labels of the current view (one undoable step; manual labels stay).
  void applyAutoLabels();
  // --- Pose correction of the selected instance (main_window_pose.cpp) ------------------------
  // Sets its pose (model -> camera) as one undoable edit, in every view of the scene where the
  // views have camera poses; false when nothing is selected or the edit failed.
  bool setSelectedPose(const Eigen::Isometry3d& pose, const QString& why) override;
  // Moves it by `translation` (metres) and turns it by `rotation` (axis * angle, radians) about
  // its centre, both in the camera frame (the keyboard nudges).
  void nudgeSelected(const Eigen::Vector3d& translation, const Eigen::Vector3d& rotation);
  // Nudges of one instance within this many ms of each other are one undo step (2000 ms).
  void setNudgeRunInterval(int ms) { nudgeRunMs_ = ms; }
  // Shows the 2D view, visibility and Properties for the selected instance at `pose` without
  // an edit (a gizmo drag calls it on every move; builds are coalesced to the newest pose).
  void previewPose(const Eigen::Isometry3d& pose);
  // Previews built so far (for the live-update benchmark and tests).
  int livePreviewCount() const { return previewCount_; }
  // Time spent building and showing them (rendering, overlays, docks; not the 3D frame).
  double livePreviewSeconds() const { return previewSeconds_; }
  // Refines the selected instance's pose by ICP on a worker thread; snapped(applied) follows,
  // and the Properties dock shows the residual before and after.
  void snapSelected();
  // Point-pair placement of the selected instance: start, then each image click is a pick
  // (alternately on the model's rendered surface and on the observed point where it belongs;
  // returns whether the click was taken), apply with three pairs or more, or cancel.
  void startPlacement();
  bool placementPick(int u, int v);
  bool applyPlacement();
  void cancelPlacement();
  bool isPlacing() const;
  // Computes the visibility of every corrected instance of the dataset in the background
  // (progress, Cancel) and applies the automatic labels as one undoable step; manual labels
  // stay. datasetAutoLabelled(changed labels, or -1 on failure) follows.
  void autoLabelDataset();
  // Selects the next instance that needs review, moving on through the views when this one has
  // none left.
  void selectNextNeedingReview();
  const AnnotationDocument* document() const { return document_.get(); }
  History* history() const override { return history_.get(); }

  const Dataset* dataset() const { return dataset_.get(); }
  std::shared_ptr<const ViewBundle> currentBundle() const override { return bundle_; }
  std::shared_ptr<const View> currentView() const;
  int selectedInstance() const override { return selectedInstance_; }
  int selectedHypothesis() const override { return selectedHypothesis_; }
  const HypothesisSet* hypotheses() const;

  QTreeWidget* browser() const { return browser_; }
  CloudView* cloudView() const { return cloudView_; }
  ImageView* imageView() const { return imageView_; }
  InstanceTable* instanceTable() const { return instances_; }
  // The background jobs and their status bar rows.
  JobManager* jobs() const { return jobs_; }
  JobsBar* jobsBar() const { return jobsBar_; }
  HypothesisTable* hypothesisTable() const { return hypothesisTable_; }
  // The lower half of the Hypotheses dock: the detector's reasons for the selected hypothesis.
  DetectionBreakdown* detectionBreakdown() const { return breakdown_; }
  DetectionController* detection() const { return detection_; }
  class InstanceEditController* instanceEdits() const {
    return instanceEdits_;
  }
  PropertiesPanel* propertiesPanel() const { return properties_; }
  QUndoStack* undoStack() const { return undoStack_; }
  QAction* action(const QString& objectName) const;

  // An exception that escaped an event handler (gts::ui::Application catches it): says so, and
  // that the corrections are kept.
  void showUnexpectedError(const QString& message);
  // Whether an error dialog is shown for failures (tests turn it off and read lastError()).
  void setErrorDialogsEnabled(bool on) { errorDialogs_ = on; }
  QString lastError() const { return lastError_; }
  // Hypotheses scoring below are drawn dimmed and not counted (Detection -> Score threshold).
  void setScoreThreshold(double minScore);
  double scoreThreshold() const override;
  // Scores the hypotheses again against the corrected labels (the Scores dock); rescored
  // follows. Runs by itself after every edit, import and threshold change.
  void rescore();
  ScorePanel* scorePanel() const { return scores_; }
  // Side by side (splitter) or as tabs.
  void setTabbedViews(bool tabs);
  // How the views share the central area while not tabbed: Qt::Horizontal = side by side.
  Qt::Orientation splitOrientation() const;

 Q_SIGNALS:
  void datasetOpened(const QString& path);
  void openFailed(const QString& message);
  void viewShown(int sceneIndex, int viewIndex);
  // The view the user went to cannot be loaded: it is shown empty, with `error`.
  void viewLoadFailed(int sceneIndex, int viewIndex, const QString& error);
  void hypothesesImported(int count);
  void projectOpened(const QString& file);
  void exported(const QString& folder);
  void exportFailed(const QString& message);
  void autosaved(const QString& file);
  void rescored();
  void datasetAutoLabelled(int changed);
  void snapped(bool applied);
  void importFailed(const QString& message);
  void selectionChanged(int instanceIndex);

 protected:
  void closeEvent(QCloseEvent* event) override;
  bool eventFilter(QObject* watched, QEvent* event) override;

 private:
  void buildDocks();
  void buildMenus();
  void buildStatusBar();
  void adaptSplit();  // the views side by side or stacked, whichever shows the image larger
  void populateBrowser(const DatasetSummary& summary);
  void onBrowserSelection();
  // WindowContext: what the controllers see of the window.
  std::shared_ptr<Dataset> openDatasetPtr() const override { return dataset_; }
  AnnotationDocument* openDocument() const override { return document_.get(); }
  long revision() const override { return revision_; }
  JobManager& jobManager() const override { return *jobs_; }
  std::shared_ptr<const HypothesisSet> loadedHypotheses() const override;
  bool resultsAreARun() const override;
  void reportError(const QString& message) override;
  void showStatus(const QString& message, int milliseconds = 0) override;
  void stepView(int step);
  void stepScene(int step);
  void rebuildCurrentView();
  bool restorePendingProject();
  void resetDocument();
  Project currentProject() const;
  void buildPoseMenu();
  // The pose edit; with mergeWithLast it joins the last edit into one undo step.
  bool applySelectedPose(const Eigen::Isometry3d& pose, const QString& why, bool mergeWithLast);
  void updatePoseGizmo();
  void scopeToViews(
      QAction* action) override;  // a pose key: active while a view has the focus  // shows
                                  // the gizmo on the selected instance, or hides it
  void scheduleRescore();
  std::optional<InstanceKey> selectedKey() const override;
  Eigen::Vector3d selectedCentre() const;           // the selected instance's posed model centre
  Eigen::Isometry3d selectedPose() const override;  // its pose in the document
  void autosaveIfChanged();
  void discardAutosave();
  void releaseAutosave();
  // Asks to save unsaved changes before they would be lost; false when the user cancels.
  bool confirmDiscard();
  void prefetchNext();
  BundleBuilder::HypothesisInput inputFor(int sceneIndex, int viewIndex) const;
  void applyBundle(std::shared_ptr<const ViewBundle> bundle);
  // A view that failed to load: shown as an empty state (nothing selectable or editable) with
  // the error, and marked in the browser.
  void showEmptyView(const QString& error);
  void markBrowserItem(const QString& error);  // empty: the item looks normal again
  void updateReviewCount();  // the shown view's Review column, from its measurement
  QTreeWidgetItem* currentBrowserItem() const;
  void addRecent(const QString& path);
  void refreshRecentMenu();
  void showShortcuts();
  void onHover(int u, int v, double depth, int instance);

  std::shared_ptr<Dataset> dataset_;
  std::shared_ptr<BundleBuilder> builder_;
  std::shared_ptr<AnnotationDocument> document_;  // the corrections; GUI thread only
  std::unique_ptr<History> history_;
  class UndoAdapter* undoAdapter_ = nullptr;
  long revision_ = 0;  // bumped on every edit, undo and redo
  std::shared_ptr<const ViewBundle> bundle_;
  int currentScene_ = -1, currentViewIndex_ = -1;
  int selectedInstance_ = -1, selectedHypothesis_ = -1;

  QTreeWidget* browser_ = nullptr;
  InstanceTable* instances_ = nullptr;
  PropertiesPanel* properties_ = nullptr;
  ScorePanel* scores_ = nullptr;
  class ScoreController* scoring_ = nullptr;
  HypothesisTable* hypothesisTable_ = nullptr;
  DetectionBreakdown* breakdown_ = nullptr;
  CloudView* cloudView_ = nullptr;
  ImageView* imageView_ = nullptr;
  QSplitter* splitter_ = nullptr;
  QTabWidget* tabs_ = nullptr;
  QUndoStack* undoStack_ = nullptr;
  QMenu* recentMenu_ = nullptr;
  QMenu* viewMenu_ = nullptr;

  QLabel* statusLabel_ = nullptr;
  QLabel* cursorLabel_ = nullptr;
  JobManager* jobs_ = nullptr;  // every background job, its progress and its cancel
  class ExportController* exports_ = nullptr;
  class AutoLabelController* autoLabels_ = nullptr;
  class AlignController* align_ = nullptr;
  DetectionController* detection_ = nullptr;
  class InstanceEditController* instanceEdits_ = nullptr;  // add, delete, promote
  // An instance just added or promoted: selected (and snapped) once the view shows it.
  std::optional<std::pair<InstanceKey, bool>>
      selectWhenShown_;  // the results loaded and their threshold
  JobsBar* jobsBar_ = nullptr;

  QString projectFile_;
  std::shared_ptr<struct PendingProject> pending_;  // a project whose dataset is being opened
  QString lastError_;
  bool errorDialogs_ = true;
  bool gizmoEnabled_ = true;
  std::optional<Eigen::Isometry3d> previewPose_;  // the newest dragged pose not yet previewed
  bool previewScheduled_ = false;
  std::tuple<int, int, int> previewFor_{-1, -1, -1};  // scene, view, instance of previewPose_
  int previewCount_ = 0;
  // The last pose edit, and the last nudge with its instance and time (a run of nudges merges).
  const Command* lastPoseCommand_ = nullptr;
  const Command* lastNudge_ = nullptr;
  std::optional<InstanceKey> lastNudgeKey_;
  QElapsedTimer lastNudgeTime_;
  int nudgeRunMs_ = 2000;
  double previewSeconds_ = 0;
  QTimer* autosaveTimer_ = nullptr;
  QString lastAutosave_;                     // the sidecar this session writes (or restored from)
  std::unique_ptr<QLockFile> autosaveLock_;  // held while lastAutosave_ is this session's
  long autosavedRevision_ = 0;               // revision_ when it was written
  bool restoredUnsaved_ = false;  // the corrections came from an autosave and are not saved
};

}  // namespace ui
}  // namespace gts
