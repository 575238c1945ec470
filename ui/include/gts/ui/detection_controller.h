#pragma once
// The Detection menu and the results it holds: training the built-in detector's models from the
// open dataset, running it on this view, this scene or the whole dataset (a background job whose
// results land view by view as they finish), cancelling it, saving a run (BOP CSV + breakdown
// JSON), importing results from a BOP CSV, and the score threshold below which hypotheses are
// dimmed and not counted. What it holds travels with the project (its files and threshold).
//
// Train (detection_training.cpp) and run (detection_runs.cpp) are their own files; this
// header's other members are in detection_controller.cpp.
#include <QObject>
#include <QStringList>
#include <map>
#include <memory>
#include <set>
#include <utility>

class QAction;
class QMenu;
class QTimer;
class QWidget;

namespace gts {
class HypothesisSet;
}
namespace gts::detect {
struct ViewDetections;
struct DetectionRun;
enum class BlendMethod;
enum class VerifyMethod;
}  // namespace gts::detect

namespace gts::ui {

class WindowContext;
struct LoadedDetector;  // detection_runs.cpp
struct DetectionInbox;

class DetectionController : public QObject {
  Q_OBJECT
 public:
  // `dialogParent`: the window the file and threshold dialogs belong to.
  DetectionController(WindowContext& context, QWidget* dialogParent);
  ~DetectionController() override;
  // Train models…, Run on this view / scene / whole dataset, Method (no blending, blending,
  // blending + metafeatures), Verification (none, global MCTS, global MCTS + physics), Cancel
  // detection, Show rejected candidates, Import results… (Ctrl+I),
  // Save results as…, Score threshold…, Clear hypotheses.
  void addActions(QMenu* menu);

  // --- Models (detection_training.cpp) -------------------------------------------------------
  // The models folder detection uses: the one chosen or trained last, else the open dataset's
  // cache folder (defaultModelsFolder).
  QString modelsFolder() const;
  void setModelsFolder(const QString& folder);
  // Whether one was chosen or trained into (the project keeps it), not the default.
  bool hasChosenModelsFolder() const { return !modelsFolder_.isEmpty(); }
  // Where models of the open dataset go unless the user picks a folder: under the user's cache
  // folder, named after the dataset — never inside it.
  QString defaultModelsFolder() const;
  // Trains from the open dataset into `folder` in the background (Train job: progress, Cancel);
  // modelsTrained or trainFailed follows. The folder is replaced only once the new models are
  // complete; a non-empty folder that holds no models is refused (it is not ours to replace).
  void trainModels(const QString& folder);

  // --- Runs (detection_runs.cpp) -------------------------------------------------------------
  enum class Scope { View, Scene, Dataset };
  // Runs the detector with the models of modelsFolder() on the current view, its scene or every
  // view (Detect job). Each view's results replace that view's as it finishes (viewsDetected);
  // detectionFinished follows, or detectionFailed. Cancelling keeps the views already done.
  void runDetection(Scope scope);
  void cancelDetection();
  bool isDetecting() const;
  // Writes the loaded run (built-in results) as `csv` and its breakdown beside it; false with
  // the error reported when it fails or there is no run. On this thread: for a project being
  // saved, which names the file only once it is written.
  bool saveResults(const QString& csv);
  // The same in the background (SaveResults job; "Save results as…"): a whole dataset's
  // breakdown is tens of megabytes, seconds of writing the window must not freeze for. The
  // results as they are now are written; resultsSaved or saveFailed follows. The loaded results
  // count as saved in `csv` only if nothing replaced them meanwhile.
  void saveResultsInBackground(const QString& csv);
  // Whether the loaded results are a run not yet written to a file.
  bool hasUnsavedRun() const { return unsavedRun_; }
  // For a project being saved as `projectFile`: writes an unsaved run beside it
  // (<project>.detections.csv + .json) so that resultFiles() names it; false on failure.
  bool storeWithProject(const QString& projectFile);

  // The loaded built-in run as a whole (models, parameters and every view's breakdown), for
  // evaluating the methods again from it; null when the results have no breakdown.
  std::shared_ptr<const detect::DetectionRun> currentRun() const;
  // The detector's explanation of one view (null: imported results, or not run there).
  std::shared_ptr<const detect::ViewDetections> breakdown(int sceneId, int viewId) const;
  // Names the hypotheses of one view: equal versions, equal hypotheses (for the view cache).
  long version(int sceneId, int viewId) const;
  // The paper's method the next run uses: the hand-set rules, blending, or blending with
  // metafeatures (the last two with the blender `gtstudio-cli train --blender` leaves beside the
  // models; a run without one fails and says so).
  detect::BlendMethod method() const { return method_; }
  void setMethod(detect::BlendMethod method);
  // The global verification the next run applies after the method: none, the tree search over
  // each view's hypotheses against its depth, or that with constrained physics (the kept poses
  // settled on the table). It renders the dataset's meshes.
  detect::VerifyMethod verifyMethod() const { return verify_; }
  bool physics() const { return physics_; }
  void setVerification(detect::VerifyMethod method, bool physics);
  // Whether best candidates the rules rejected are drawn (styled apart) or hidden.
  bool showRejected() const { return showRejected_; }
  void setShowRejected(bool show);

  // --- Results files and threshold (detection_controller.cpp) --------------------------------
  // Reads a BOP CSV; a breakdown JSON beside it (as this program writes) brings the detector's
  // explanation and its rejected candidates back too.
  void importResults(const QString& file);
  void setScoreThreshold(double minScore);
  void clear();  // no results, threshold kept (a new dataset)

  std::shared_ptr<const HypothesisSet> hypotheses() const { return hypotheses_; }
  // How one view stands in the results (the Dataset dock's Detected column).
  struct Standing {
    enum class State { None, Results, Queued, Cancelled, Failed };
    State state = State::None;
    int declared = 0, rejected = 0;  // with results: hypotheses declared and not
  };
  Standing standing(int sceneId, int viewId) const;
  const QStringList& resultFiles() const { return resultFiles_; }
  double scoreThreshold() const { return scoreThreshold_; }  // -1e300: none

 Q_SIGNALS:
  void hypothesesImported(int count);
  void importFailed(const QString& message);
  // The results or the threshold changed: the view and the scores are stale.
  void resultsChanged();
  // Results changed for views other than the one shown: only the scores are stale.
  void scoresStale();
  void modelsTrained(const QString& folder);
  void trainFailed(const QString& message);
  void viewsDetected(int views);  // views whose results just landed
  // `views` detected in all (of `requested`); `cancelled` when stopped early.
  void detectionFinished(int views, int requested, bool cancelled);
  void detectionFailed(const QString& message);
  void standingsChanged();  // some view's standing() changed
  void resultsSaved(const QString& csv);
  void saveFailed(const QString& message);

 private:
  using ViewKey = std::pair<int, int>;
  using Breakdowns = std::map<ViewKey, std::shared_ptr<const detect::ViewDetections>>;
  // Replaces the loaded results with a whole run (an import with a breakdown) or a set.
  void setResults(std::shared_ptr<const HypothesisSet> set, Breakdowns breakdowns,
                  const QStringList& files);
  void drainInbox();  // lands the views a running detection has finished
  // Cancel asked for the Detect job: it ends at once with the views landed so far.
  void endCancelledRun(const std::shared_ptr<class Job>& job);
  void updateActions();

  WindowContext& context_;
  QWidget* dialogParent_;
  std::shared_ptr<const HypothesisSet> hypotheses_;
  Breakdowns breakdowns_;
  // Views the running detection has still to do; views a cancelled run did not reach, and views
  // a run failed on (until results land there).
  std::set<ViewKey> queued_, cancelled_, failed_;
  QStringList resultFiles_;  // the results files loaded, for the project
  double scoreThreshold_ = -1e300;
  bool unsavedRun_ = false;
  bool showRejected_ = true;
  detect::BlendMethod method_{};   // None, the first (declared opaque here: blend.h is not needed)
  detect::VerifyMethod verify_{};  // None, likewise
  bool physics_ = false;
  long baseVersion_ = 1, nextVersion_ = 1;
  std::map<ViewKey, long> viewVersions_;
  QString modelsFolder_;
  std::shared_ptr<const detect::DetectionRun> runInfo_;  // models, parameters (views empty)
  std::shared_ptr<LoadedDetector> detector_;  // kept between runs while the folder is the same
  std::shared_ptr<DetectionInbox> inbox_;     // of the running detection
  QTimer* drainTimer_ = nullptr;
  std::map<QString, QAction*> actions_;
};

}  // namespace gts::ui
