#include "gts/ui/main_window.h"

#include <QAction>
#include <QApplication>
#include <QDockWidget>
#include <QFileDialog>
#include <QFutureWatcher>
#include <QHeaderView>
#include <QKeySequence>
#include <QLabel>
#include <QMenuBar>
#include <QMessageBox>
#include <QProgressBar>
#include <QSettings>
#include <QStatusBar>
#include <QTreeWidget>
#include <QtConcurrent/QtConcurrent>

#include "gts/common/error.h"
#include "gts/dataset/dataset.h"
#include "gts/dataset/summary.h"
#include "gts/io/open_dataset.h"
#include "gts/ui/cloud_view.h"

namespace gts::ui {

namespace {
// The outcome of background work: a value or the error message.
template <typename T>
struct Outcome {
  std::shared_ptr<T> value;
  QString error;
};
// An opened dataset with its per-view counts, both made off the GUI thread.
struct Opened {
  std::shared_ptr<Dataset> dataset;
  DatasetSummary summary;
};
}  // namespace

MainWindow::MainWindow(QWidget* parent) : QMainWindow(parent) {
  setWindowTitle("GT Studio");
  setObjectName("MainWindow");
  cloudView_ = new CloudView(this);
  cloudView_->setObjectName("CloudView");
  setCentralWidget(cloudView_);

  browser_ = new QTreeWidget(this);
  browser_->setObjectName("DatasetBrowser");
  browser_->setHeaderLabels({"Scene / view", "Views", "Instances"});
  browser_->header()->setSectionResizeMode(0, QHeaderView::Stretch);
  auto* dock = new QDockWidget("Dataset", this);
  dock->setObjectName("DatasetDock");
  dock->setWidget(browser_);
  addDockWidget(Qt::LeftDockWidgetArea, dock);
  connect(browser_, &QTreeWidget::itemSelectionChanged, this, &MainWindow::onBrowserSelection);

  statusLabel_ = new QLabel("No dataset", this);
  statusBar()->addWidget(statusLabel_, 1);
  progress_ = new QProgressBar(this);
  progress_->setMaximumWidth(200);
  progress_->setVisible(false);
  statusBar()->addPermanentWidget(progress_);

  buildMenus();
  resize(1280, 800);
  QSettings settings;
  restoreGeometry(settings.value("window/geometry").toByteArray());
  restoreState(settings.value("window/state").toByteArray());
}

MainWindow::~MainWindow() {
  QSettings settings;
  settings.setValue("window/geometry", saveGeometry());
  settings.setValue("window/state", saveState());
}

void MainWindow::buildMenus() {
  QMenu* file = menuBar()->addMenu("&File");
  QAction* open = file->addAction("&Open dataset…", this, [this] {
    const QString dir = QFileDialog::getExistingDirectory(this, "Open dataset");
    if (!dir.isEmpty()) openDataset(dir);
  });
  open->setShortcut(QKeySequence::Open);
  file->addSeparator();
  QAction* quit = file->addAction("&Quit", qApp, &QApplication::closeAllWindows);
  quit->setShortcut(QKeySequence::Quit);

  QMenu* view = menuBar()->addMenu("&View");
  QAction* next = view->addAction("&Next view", this, [this] { nextView(+1); });
  next->setShortcut(QKeySequence(Qt::Key_PageDown));
  QAction* prev = view->addAction("&Previous view", this, [this] { nextView(-1); });
  prev->setShortcut(QKeySequence(Qt::Key_PageUp));

  QMenu* help = menuBar()->addMenu("&Help");
  help->addAction("&About GT Studio", this, [this] {
    QMessageBox::about(this, "About GT Studio",
                       "GT Studio 0.1 — inspect, relabel and export RGB-D object-instance "
                       "ground truth.");
  });
}

void MainWindow::setBusy(const QString& what) {
  statusLabel_->setText(what);
  progress_->setRange(0, 0);
  progress_->setVisible(true);
}

void MainWindow::setIdle() { progress_->setVisible(false); }

void MainWindow::reportError(const QString& message) {
  lastError_ = message;
  statusBar()->showMessage(message, 15000);
  if (errorDialogs_) QMessageBox::warning(this, "GT Studio", message);
}

void MainWindow::openDataset(const QString& path) {
  const quint64 request = ++openRequest_;
  setBusy("Opening " + path + " …");
  auto* watcher = new QFutureWatcher<Outcome<Opened>>(this);
  connect(watcher, &QFutureWatcher<Outcome<Opened>>::finished, this, [this, watcher, request,
                                                                      path] {
    const Outcome<Opened> result = watcher->result();
    watcher->deleteLater();
    if (request != openRequest_) return;  // a newer open superseded this one
    setIdle();
    if (!result.value) {
      // The previous dataset stays open.
      statusLabel_->setText(dataset_ ? QString::fromStdString(dataset_->root().string())
                                     : QString("No dataset"));
      reportError("Cannot open dataset: " + result.error);
      Q_EMIT openFailed(result.error);
      return;
    }
    dataset_ = result.value->dataset;
    currentView_.reset();
    populateBrowser(result.value->summary);
    statusLabel_->setText(QString("%1 — %2, %3 scenes, %4 views")
                              .arg(path)
                              .arg(QString::fromStdString(dataset_->format()))
                              .arg(dataset_->scenes().size())
                              .arg(dataset_->viewCount()));
    setWindowTitle("GT Studio — " + path);
    Q_EMIT datasetOpened(path);
    if (!dataset_->scenes().empty() && !dataset_->scenes()[0].views.empty()) showView(0, 0);
  });
  watcher->setFuture(QtConcurrent::run([path]() -> Outcome<Opened> {
    try {
      auto opened = std::make_shared<Opened>();
      opened->dataset = gts::openDataset(path.toStdString());
      NullProgress quiet;
      opened->summary = summarizeDataset(*opened->dataset, quiet);
      return {opened, {}};
    } catch (const std::exception& e) {
      return {nullptr, QString::fromUtf8(e.what())};
    }
  }));
}

void MainWindow::populateBrowser(const DatasetSummary& summary) {
  const QSignalBlocker block(browser_);
  browser_->clear();
  std::size_t flat = 0;  // index into summary.perView, which is in scene/view order
  for (std::size_t s = 0; s < dataset_->scenes().size(); ++s) {
    const SceneInfo& scene = dataset_->scenes()[s];
    auto* sceneItem = new QTreeWidgetItem(browser_);
    sceneItem->setText(0, QString::fromStdString(scene.name));
    sceneItem->setText(1, QString::number(scene.views.size()));
    sceneItem->setData(0, Qt::UserRole, QPoint(int(s), -1));
    int sceneInstances = 0;
    for (std::size_t v = 0; v < scene.views.size(); ++v) {
      auto* viewItem = new QTreeWidgetItem(sceneItem);
      viewItem->setText(0, QString("view %1").arg(scene.views[v].id));
      viewItem->setData(0, Qt::UserRole, QPoint(int(s), int(v)));
      viewItem->setText(2, QString::number(summary.perView[flat].instances));
      sceneInstances += summary.perView[flat++].instances;
    }
    sceneItem->setText(2, QString::number(sceneInstances));
  }
  browser_->expandToDepth(0);
}

void MainWindow::onBrowserSelection() {
  const auto items = browser_->selectedItems();
  if (items.isEmpty()) return;
  const QPoint idx = items.front()->data(0, Qt::UserRole).toPoint();
  showView(idx.x(), idx.y() < 0 ? 0 : idx.y());
}

void MainWindow::nextView(int step) {
  if (!dataset_) return;
  // Walk the flattened (scene, view) list.
  std::vector<QPoint> all;
  for (std::size_t s = 0; s < dataset_->scenes().size(); ++s)
    for (std::size_t v = 0; v < dataset_->scenes()[s].views.size(); ++v) all.emplace_back(s, v);
  if (all.empty()) return;
  int cur = 0;
  if (currentView_) {
    for (std::size_t i = 0; i < all.size(); ++i) {
      const auto& scene = dataset_->scenes()[all[i].x()];
      if (scene.id == currentView_->sceneId && scene.views[all[i].y()].id == currentView_->viewId)
        cur = int(i);
    }
  }
  const int n = int(all.size());
  const QPoint p = all[((cur + step) % n + n) % n];
  showView(p.x(), p.y());
}

void MainWindow::showView(int sceneIndex, int viewIndex) {
  if (!dataset_) return;
  const quint64 request = ++viewRequest_;
  setBusy(QString("Loading view %1 of scene %2 …").arg(viewIndex).arg(sceneIndex));
  std::shared_ptr<const Dataset> dataset = dataset_;
  auto* watcher = new QFutureWatcher<Outcome<const View>>(this);
  connect(watcher, &QFutureWatcher<Outcome<const View>>::finished, this,
          [this, watcher, request, sceneIndex, viewIndex] {
            const Outcome<const View> result = watcher->result();
            watcher->deleteLater();
            if (request != viewRequest_) return;  // the user moved on: drop the stale view
            setIdle();
            if (!result.value) {
              reportError("Cannot load view: " + result.error);
              return;
            }
            currentView_ = result.value;
            cloudView_->setView(currentView_.get());
            statusLabel_->setText(
                QString("%1 — scene %2, view %3: %4 instances, %5 points")
                    .arg(QString::fromStdString(dataset_->root().string()))
                    .arg(currentView_->sceneId)
                    .arg(currentView_->viewId)
                    .arg(currentView_->instances.size())
                    .arg(cloudView_->pointCount()));
            Q_EMIT viewShown(sceneIndex, viewIndex);
          });
  watcher->setFuture(QtConcurrent::run([dataset, sceneIndex, viewIndex]() -> Outcome<const View> {
    try {
      return {dataset->view(sceneIndex, viewIndex), {}};
    } catch (const std::exception& e) {
      return {nullptr, QString::fromUtf8(e.what())};
    }
  }));
}

}  // namespace gts::ui
