#pragma once
// GT Studio's main window: a dataset browser (scenes -> views, with instance counts) and a 3D
// view of the selected view's organized cloud. Datasets and views load off the GUI thread; a
// result for a request that is no longer current is dropped.
#include <QMainWindow>
#include <QString>
#include <memory>

class QTreeWidget;
class QTreeWidgetItem;
class QProgressBar;
class QPushButton;
class QLabel;

namespace gts {
class Dataset;
struct View;
struct DatasetSummary;
namespace ui {

class CloudView;

class MainWindow : public QMainWindow {
  Q_OBJECT
 public:
  explicit MainWindow(QWidget* parent = nullptr);
  ~MainWindow() override;

  // Starts opening `path` in the background; datasetOpened or openFailed follows.
  void openDataset(const QString& path);
  // Selects (and loads in the background) the view at the given indices.
  void showView(int sceneIndex, int viewIndex);

  const Dataset* dataset() const { return dataset_.get(); }
  QTreeWidget* browser() const { return browser_; }
  CloudView* cloudView() const { return cloudView_; }
  // Whether an error dialog is shown for failures (tests turn it off and read lastError()).
  void setErrorDialogsEnabled(bool on) { errorDialogs_ = on; }
  QString lastError() const { return lastError_; }
  std::shared_ptr<const View> currentView() const { return currentView_; }

 Q_SIGNALS:
  void datasetOpened(const QString& path);
  void openFailed(const QString& message);
  void viewShown(int sceneIndex, int viewIndex);

 private:
  void buildMenus();
  void populateBrowser(const DatasetSummary& summary);
  void onBrowserSelection();
  void reportError(const QString& message);
  void setBusy(const QString& what);
  void setIdle();
  void nextView(int step);

  std::shared_ptr<Dataset> dataset_;
  std::shared_ptr<const View> currentView_;
  QTreeWidget* browser_ = nullptr;
  CloudView* cloudView_ = nullptr;
  QProgressBar* progress_ = nullptr;
  QLabel* statusLabel_ = nullptr;
  QString lastError_;
  bool errorDialogs_ = true;
  quint64 openRequest_ = 0, viewRequest_ = 0;  // newest request ids; older results are dropped
};

}  // namespace ui
}  // namespace gts
