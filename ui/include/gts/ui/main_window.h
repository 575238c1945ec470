#pragma once
// GT Studio's main window: dataset browser, instances, properties, hypotheses and scores docks
// around a 3D view and a 2D image view with synchronised selection. It composes: each concern
// is a controller with its own actions and state - navigation (open, browse, load views),
// annotation (labels, undo), pose edits, alignment, instance edits, projects and autosave,
// export, scoring, detection - and every background job is a job of one JobManager (its rules
// say which supersede or refuse which; the result of a superseded job is dropped). The window
// shows the view a controller loaded, keeps the selection in step across the views and docks,
// and offers the controllers' operations as one API (for the application and the tests).
#include <QMainWindow>
#include <QString>
#include <memory>
#include <optional>

#include <Eigen/Geometry>

#include "gts/annotate/keys.h"
#include "gts/dataset/types.h"
#include "gts/ui/window_context.h"

class QAction;
class QLabel;
class QSplitter;
class QTabWidget;
class QTreeWidget;
class QUndoStack;

namespace gts {
class AnnotationDocument;
class Dataset;
class History;
class HypothesisSet;
struct View;
namespace ui {

class AlignController;
class AnnotationController;
class AutoLabelController;
class CloudView;
class DetectionBreakdown;
class DetectionController;
class ExportController;
class HypothesisTable;
class ImageView;
class InstanceEditController;
class InstanceTable;
class JobManager;
class JobsBar;
class MeasureController;
class NavigationController;
class PendingSelection;
class PoseEditController;
class ProjectController;
class PropertiesPanel;
class ViewLayersController;
class ScoreController;
class EvaluationController;
class EvaluationDashboard;
class FailureBrowser;
class ScorePanel;
struct ViewBundle;

class MainWindow : public QMainWindow, private WindowContext {
  Q_OBJECT
 public:
  explicit MainWindow(QWidget* parent = nullptr);
  ~MainWindow() override;

  // --- The controllers ---------------------------------------------------------------------
  NavigationController* navigation() const { return navigation_; }
  AnnotationController* annotation() const { return annotation_; }
  PoseEditController* poseEdits() const { return poseEdits_; }
  ProjectController* projects() const { return projects_; }
  DetectionController* detection() const { return detection_; }
  InstanceEditController* instanceEdits() const { return instanceEdits_; }
  AlignController* alignment() const { return align_; }
  MeasureController* measure() const { return measure_; }

  // --- Their operations (main_window_api.cpp forwards each to its controller) ---------------
  void openDataset(const QString& path);         // datasetOpened or openFailed follows
  void showView(int sceneIndex, int viewIndex);  // viewShown or viewLoadFailed follows
  void importResults(const QString& file);       // hypothesesImported or importFailed follows
  void openProject(const QString& file);         // projectOpened or openFailed follows
  bool saveProject(const QString& file);         // false (error reported) when it fails
  QString projectFile() const;
  bool hasUnsavedChanges() const;
  void setAutosaveInterval(int ms);
  int autosaveInterval() const;
  QString autosaveFile() const;
  bool autosaveNow();
  static QString recoverableAutosave();
  static QString autosaveOf(const QString& projectFile);
  bool restoreAutosave(const QString& file);
  bool offerRecovery(const QString& file);
  // `format` "bop" or "willow"; exported or exportFailed follows.
  void exportDataset(const QString& format, const QString& folder, bool force);
  void exportCorrected(const QString& folder, bool willow, bool bop, bool force);
  void setSelectedLabel(VisibilityLabel label);
  void applyAutoLabels();
  void autoLabelDataset();  // datasetAutoLabelled follows
  void selectNextNeedingReview();
  bool setSelectedPose(const Eigen::Isometry3d& pose, const QString& why) override;
  void nudgeSelected(const Eigen::Vector3d& translation, const Eigen::Vector3d& rotation);
  void setNudgeRunInterval(int ms);
  void previewPose(const Eigen::Isometry3d& pose);
  int livePreviewCount() const;
  double livePreviewSeconds() const;
  void snapSelected();  // snapped follows
  void startPlacement();
  bool placementPick(int u, int v);
  bool applyPlacement();
  void cancelPlacement();
  bool isPlacing() const;
  void setScoreThreshold(double minScore);
  double scoreThreshold() const override;
  void rescore();  // rescored follows
  const HypothesisSet* hypotheses() const;

  // --- The selection and what is shown -------------------------------------------------------
  // Selects a ground-truth instance of the current view in every view and dock (-1: none).
  void selectInstance(int index) override;
  void selectHypothesis(int index);
  int selectedInstance() const override { return selectedInstance_; }
  int selectedHypothesis() const override { return selectedHypothesis_; }
  std::shared_ptr<const ViewBundle> currentBundle() const override { return bundle_; }
  std::shared_ptr<const View> currentView() const;
  const Dataset* dataset() const;
  const AnnotationDocument* document() const;
  History* history() const override;
  QUndoStack* undoStack() const;

  QTreeWidget* browser() const { return browser_; }
  CloudView* cloudView() const { return cloudView_; }
  ImageView* imageView() const { return imageView_; }
  InstanceTable* instanceTable() const { return instances_; }
  JobManager* jobs() const { return jobs_; }
  JobsBar* jobsBar() const { return jobsBar_; }
  HypothesisTable* hypothesisTable() const { return hypothesisTable_; }
  // The lower half of the Hypotheses dock: the detector's reasons for the selected hypothesis.
  DetectionBreakdown* detectionBreakdown() const { return breakdown_; }
  PropertiesPanel* propertiesPanel() const { return properties_; }
  ScorePanel* scorePanel() const { return scores_; }
  EvaluationController* evaluation() const { return evaluation_; }
  EvaluationDashboard* dashboard() const { return dashboard_; }
  FailureBrowser* failureBrowser() const { return failureBrowser_; }
  QAction* action(const QString& objectName) const;

  // An exception that escaped an event handler (gts::ui::Application catches it): says so, and
  // that the corrections are kept.
  void showUnexpectedError(const QString& message);
  // Whether an error dialog is shown for failures (tests turn it off and read lastError()).
  void setErrorDialogsEnabled(bool on) { errorDialogs_ = on; }
  QString lastError() const { return lastError_; }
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
  void evaluated();  // the Evaluation and Failures docks show a new evaluation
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
  void connectSelection();  // clicks and picks in the views and docks select
  void adaptSplit();        // the views side by side or stacked, whichever shows the image larger
  // The dataset the navigation opened replaces the work on the previous one.
  void onDatasetOpened(const QString& path);
  void rebuildCurrentView();  // an edit, undo, new results or threshold made it stale
  void applyBundle(std::shared_ptr<const ViewBundle> bundle);
  // A view that failed to load: shown as an empty state (nothing selectable or editable).
  void showEmptyView(const QString& error);
  void showShortcuts();
  void onHover(int u, int v, double depth, int instance);
  // WindowContext: what the controllers see of the window.
  std::shared_ptr<Dataset> openDatasetPtr() const override;
  AnnotationDocument* openDocument() const override;
  long revision() const override;
  JobManager& jobManager() const override { return *jobs_; }
  std::shared_ptr<const HypothesisSet> loadedHypotheses() const override;
  void reportError(const QString& message) override;
  void showStatus(const QString& message, int milliseconds = 0) override;
  bool dialogsEnabled() const override { return errorDialogs_; }
  std::optional<InstanceKey> selectedKey() const override;
  Eigen::Isometry3d selectedPose() const override;  // its pose in the document
  void selectWhenShown(const InstanceKey& key, bool snap) override;
  void selectHypothesisWhenShown(int sceneId, int viewId, int setIndex) override;
  void scopeToViews(QAction* action) override;  // a pose key: active while a view has the focus

  // The view shown and the selection in it.
  std::shared_ptr<const ViewBundle> bundle_;
  int selectedInstance_ = -1, selectedHypothesis_ = -1;
  // What to select once a view shows it (pending_selection.h).
  std::unique_ptr<PendingSelection> pending_;
  void selectPendingHypothesis();

  // Widgets.
  QTreeWidget* browser_ = nullptr;
  InstanceTable* instances_ = nullptr;
  PropertiesPanel* properties_ = nullptr;
  ScorePanel* scores_ = nullptr;
  EvaluationDashboard* dashboard_ = nullptr;
  FailureBrowser* failureBrowser_ = nullptr;
  HypothesisTable* hypothesisTable_ = nullptr;
  DetectionBreakdown* breakdown_ = nullptr;
  CloudView* cloudView_ = nullptr;
  ImageView* imageView_ = nullptr;
  QSplitter* splitter_ = nullptr;
  QTabWidget* tabs_ = nullptr;
  QLabel* statusLabel_ = nullptr;
  QLabel* cursorLabel_ = nullptr;
  JobsBar* jobsBar_ = nullptr;

  // Controllers.
  JobManager* jobs_ = nullptr;  // every background job, its progress and its cancel
  NavigationController* navigation_ = nullptr;
  AnnotationController* annotation_ = nullptr;
  PoseEditController* poseEdits_ = nullptr;
  ProjectController* projects_ = nullptr;
  ExportController* exports_ = nullptr;
  AutoLabelController* autoLabels_ = nullptr;
  AlignController* align_ = nullptr;
  MeasureController* measure_ = nullptr;    // View -> Measure distance
  ViewLayersController* layers_ = nullptr;  // View -> Layers, Cloud colour
  ScoreController* scoring_ = nullptr;
  EvaluationController* evaluation_ = nullptr;
  DetectionController* detection_ = nullptr;
  InstanceEditController* instanceEdits_ = nullptr;  // add, delete, promote

  QString lastError_;
  bool errorDialogs_ = true;
  bool sizeDocksToColumns_ = false;  // the first view's Instances columns size the left docks
};

}  // namespace ui
}  // namespace gts
