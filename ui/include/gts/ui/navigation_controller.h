#pragma once
// The open dataset and the way through it: opening a dataset, the Dataset dock (the browser of
// scenes and views, with each view's count of instances needing review), loading the view the
// user goes to, stepping through views and scenes (View menu), building the next view ahead,
// and looking for the next instance needing review (Ctrl+R). Opening and loading are jobs of
// the job manager: a newer one supersedes the older, whose result is dropped, so a slow load
// never overwrites what the user moved on to. The Review column of views not shown yet comes
// from a background survey of every view (navigation_survey.cpp).
#include <QObject>
#include <QString>
#include <map>
#include <memory>
#include <mutex>
#include <utility>
#include <vector>

#include "gts/ui/bundle_builder.h"

class QAction;
class QLabel;
class QTimer;
class QMenu;
class QTreeWidget;
class QTreeWidgetItem;

namespace gts {
class Dataset;
struct DatasetSummary;
namespace ui {

class DetectionController;
class WindowContext;
struct ViewBundle;

class NavigationController : public QObject {
  Q_OBJECT
 public:
  // The browser lists the dataset's views; the label is the status bar's line about the view.
  NavigationController(WindowContext& context, const DetectionController& detection,
                       QTreeWidget* browser, QLabel* statusLine, QObject* parent);

  // Starts opening `path` - with the meshes of `attachedModels` as its objects when given (a
  // folder of PCD clouds has none of its own); datasetOpened or openFailed follows (the open
  // dataset stays open until the new one is).
  void openDataset(const QString& path, const QString& attachedModels = QString());
  // The models folder attached to the open dataset (empty: none).
  QString attachedModels() const { return attachedModels_; }
  const std::shared_ptr<Dataset>& dataset() const { return dataset_; }
  // The builder of the open dataset's views (null while none is open).
  const std::shared_ptr<BundleBuilder>& builder() const { return builder_; }

  // Goes to a view: selects it in the browser and loads it; bundleLoaded, then viewShown, or
  // viewLoadFailed follows.
  void showView(int sceneIndex, int viewIndex);
  void showFirstView();
  void reshowCurrentView();  // after an edit, an undo or new results
  void stepView(int step);   // through all views in order, wrapping
  void stepScene(int step);  // to the first view of the next scene with views
  int currentScene() const { return currentScene_; }
  int currentViewIndex() const { return currentViewIndex_; }

  // What a view is built from now: the corrected instances, the results and their threshold.
  BundleBuilder::HypothesisInput inputFor(int sceneIndex, int viewIndex) const;
  // Selects the next instance needing review, moving on through the views (measured in the
  // background, without showing each) when the one shown has none left.
  void selectNextNeedingReview();

  // Next / previous view and scene (View menu).
  void addActions(QMenu* view);
  // "Next instance needing review" (Ctrl+R; the Edit menu).
  QAction* nextReviewAction();

  // Measures, in the background, every view whose ground truth changed since it was last
  // measured (all of them after an open), for the Review column, waiting while any other job
  // runs; a newer survey supersedes it. Starts after `delayMs` (each call
  // restarts the wait, so that a run of edits leads to one survey). The survey after an open
  // first reads every object's mesh.
  void scheduleSurvey(int delayMs = 1500);
  // Views the running survey has still to measure (0 when none runs).
  int surveyRemaining() const { return surveyRemaining_; }

 Q_SIGNALS:
  // A survey measured every view it had to (`views` of them).
  void surveyFinished(int views);
  void datasetOpened(const QString& path);
  void openFailed(const QString& error);
  void bundleLoaded(std::shared_ptr<const ViewBundle> bundle);  // show it, then viewShown
  void viewShown(int sceneIndex, int viewIndex);
  // The view gone to cannot be loaded: show it empty, with `error`.
  void viewLoadFailed(int sceneIndex, int viewIndex, const QString& error);

 private:
  void populateBrowser(const DatasetSummary& summary);
  void onBrowserSelection();
  void updateReviewCount();     // the shown view's Review column, from its measurement
  void updateDetectedColumn();  // every view's standing in the detector's results
  void markBrowserItem(const QString& error);  // empty: the item looks normal again
  QTreeWidgetItem* currentBrowserItem() const;
  void prefetchNext();
  // Shows what a view load delivered: its bundle, or (null) its error.
  void finishShow(const std::shared_ptr<const ViewBundle>& bundle, const QString& error,
                  qint64 elapsedMs);
  // The survey (navigation_survey.cpp).
  struct ReviewCount {
    int review = 0, contradicted = 0;
  };
  static ReviewCount countReview(const ViewBundle& bundle);
  // Sets a view's Review cell and its scene's sum.
  void setReviewCell(QTreeWidgetItem* item, ReviewCount count);
  void startSurvey();
  void applySurveyed();  // the results the survey's worker has queued so far
  struct Surveyed {
    int scene = -1, view = -1;
    std::size_t fingerprint = 0;
    ReviewCount count;
  };

  WindowContext& context_;
  const DetectionController& detection_;
  QTreeWidget* browser_;
  QLabel* statusLine_;
  QAction* nextReview_ = nullptr;
  std::shared_ptr<Dataset> dataset_;
  QString attachedModels_;
  std::shared_ptr<BundleBuilder> builder_;
  int currentScene_ = -1, currentViewIndex_ = -1;
  long showSerial_ = 0;  // of the newest showView(): an older one's delivery is dropped
  bool surveyAfterFirstView_ = false;
  QTimer* surveyDelay_ = nullptr;
  QTimer* surveyPoll_ = nullptr;
  int surveyRemaining_ = 0;
  // Per view, the fingerprint of the ground truth it was last measured with.
  std::map<std::pair<int, int>, std::size_t> surveyedWith_;
  // Filled by the survey's worker, emptied on this thread.
  std::shared_ptr<std::mutex> surveyMutex_ = std::make_shared<std::mutex>();
  std::shared_ptr<std::vector<Surveyed>> surveyQueue_ = std::make_shared<std::vector<Surveyed>>();
};

}  // namespace ui
}  // namespace gts
