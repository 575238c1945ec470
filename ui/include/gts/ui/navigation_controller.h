#pragma once
// The open dataset and the way through it: opening a dataset, the Dataset dock (the browser of
// scenes and views, with each view's count of instances needing review, measured for views not
// shown yet by a background survey - review_survey.h), loading the view the
// user goes to, stepping through views and scenes (View menu), building the next view ahead,
// and looking for the next instance needing review (Ctrl+R). Opening and loading are jobs of
// the job manager: a newer one supersedes the older, whose result is dropped, so a slow load
// never overwrites what the user moved on to.
#include <QObject>
#include <QString>
#include <memory>

#include "gts/ui/bundle_builder.h"

class QAction;
class QLabel;
class QMenu;
class QTreeWidget;
class QTreeWidgetItem;

namespace gts {
class Dataset;
struct DatasetSummary;
namespace ui {

class DetectionController;
class ReviewSurvey;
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
  // The view at (sceneIndex, viewIndex) was asked for last and its bundle is still on its way
  // (being built, or built and about to be shown): what the window shows of it will be replaced.
  bool showPending(int sceneIndex, int viewIndex) const;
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
  // Measures the views not shown yet for the Review column.
  ReviewSurvey* survey() const { return survey_; }

 Q_SIGNALS:
  void datasetOpened(const QString& path);
  void openFailed(const QString& error);
  void bundleLoaded(std::shared_ptr<const ViewBundle> bundle);  // show it, then viewShown
  void viewShown(int sceneIndex, int viewIndex);
  // The view gone to cannot be loaded: show it empty, with `error`.
  void viewLoadFailed(int sceneIndex, int viewIndex, const QString& error);

 private:
  void populateBrowser(const DatasetSummary& summary);
  void onBrowserSelection();
  void updateReviewCount();  // the shown view's Review column, from its measurement
  void setReviewCell(QTreeWidgetItem* item, int review, int contradicted);
  void updateDetectedColumn();                 // every view's standing in the detector's results
  void markBrowserItem(const QString& error);  // empty: the item looks normal again
  QTreeWidgetItem* currentBrowserItem() const;
  void prefetchNext();
  // Shows what a view load delivered: its bundle, or (null) its error.
  void finishShow(const std::shared_ptr<const ViewBundle>& loaded, const QString& error,
                  qint64 elapsedMs);

  WindowContext& context_;
  const DetectionController& detection_;
  QTreeWidget* browser_;
  QLabel* statusLine_;
  QAction* nextReview_ = nullptr;
  ReviewSurvey* survey_;
  std::shared_ptr<Dataset> dataset_;
  QString attachedModels_;
  std::shared_ptr<BundleBuilder> builder_;
  int currentScene_ = -1, currentViewIndex_ = -1;
  long showSerial_ = 0;   // of the newest showView(): an older one's delivery is dropped
  long shownSerial_ = 0;  // of the showView() whose view (or error) was shown last
  int queuedShows_ = 0;   // views built ahead whose showing is queued on the event loop
};

}  // namespace ui
}  // namespace gts
