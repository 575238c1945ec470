// Detection in the window, on real widgets: training and running the built-in detector as
// background jobs (progress, Cancel), results landing view by view while the user browses, orbits
// and edits, the Hypotheses dock's breakdown matching the core's output for the same view, a
// candidate's inliers drawn in both views, an export and a detection each with its own Cancel,
// and a run surviving a project's save and reopen.
#include <QVTKOpenGLNativeWidget.h>
#include <vtkCamera.h>
#include <vtkRenderer.h>
#include <QAction>
#include <QApplication>
#include <QDir>
#include <QElapsedTimer>
#include <QFileDialog>
#include <QFileInfo>
#include <QLabel>
#include <QMouseEvent>
#include <QPushButton>
#include <QSignalSpy>
#include <QStatusBar>
#include <QSurfaceFormat>
#include <QThreadPool>
#include <QTimer>
#include <QTreeWidget>
#include <QtTest>
#include <cmath>
#include <filesystem>
#include <map>
#include <opencv2/core.hpp>

#include "gts/annotate/document.h"
#include "gts/dataset/dataset.h"
#include "gts/dataset/hypothesis.h"
#include "gts/detect/breakdown.h"
#include "gts/detect/detector.h"
#include "gts/detect/global_verify.h"
#include "gts/detect/models.h"
#include "gts/detect/run.h"
#include "gts/io/open_dataset.h"
#include "gts/ui/cloud_view.h"
#include "gts/ui/detection_breakdown.h"
#include "gts/ui/detection_controller.h"
#include "gts/ui/hypothesis_table.h"
#include "gts/ui/image_view.h"
#include "gts/ui/job_manager.h"
#include "gts/ui/jobs_bar.h"
#include "gts/ui/main_window.h"
#include "gts/ui/view_bundle.h"
#include "ui_test_support.h"

namespace fs = std::filesystem;
using gts::ui::DetectionController;
using gts::ui::JobKind;
using gts::ui::MainWindow;
using Scope = gts::ui::DetectionController::Scope;

namespace {
QWidget* rowNamed(const gts::ui::JobsBar& bar, const QString& prefix) {
  for (int i = 0; i < bar.rowCount(); ++i) {
    auto* label = bar.row(i)->findChild<QLabel*>("JobName");
    if (label && label->accessibleName().startsWith(prefix)) return bar.row(i);
  }
  return nullptr;
}
}  // namespace

class DetectionTest : public QObject {
  Q_OBJECT
 private:
  QString dataset_, models_;

  // Trains once into models_ (the first test checks how).
  bool train(MainWindow& w) {
    QSignalSpy trained(w.detection(), &DetectionController::modelsTrained);
    w.detection()->trainModels(models_);
    return trained.wait(240000);
  }

  // Opens the dataset in `w` and runs the detector on its first view with the trained models.
  bool detectTheFirstView(MainWindow& w) const {
    if (!gts::uitest::openInWindow(w, dataset_)) return false;
    w.detection()->setModelsFolder(models_);
    QSignalSpy finished(w.detection(), &DetectionController::detectionFinished);
    w.detection()->runDetection(Scope::View);
    return finished.wait(120000) && finished.first().at(0).toInt() == 1 &&
           !finished.first().at(2).toBool();
  }

 private Q_SLOTS:
  // How many views' Detected column (Dataset dock) reads `text` ("" counts views with none).
  static int countDetected(MainWindow& w, const QString& text) {
    int n = 0;
    for (int s = 0; s < w.browser()->topLevelItemCount(); ++s)
      for (int v = 0; v < w.browser()->topLevelItem(s)->childCount(); ++v)
        n += w.browser()->topLevelItem(s)->child(v)->text(4) == text;
    return n;
  }

  void initTestCase() {
    gts::SynthOptions o = gts::SynthOptions::small();
    o.objects = 3;
    o.imposters = 1;
    o.scenes = 2;
    o.viewsPerScene = 4;
    o.trainingViews = 16;
    dataset_ = gts::uitest::syntheticDataset("detect-ui", o);
    const fs::path models = fs::path(GTS_TEST_TMP) / "detect-ui-models";
    fs::remove_all(models);
    models_ = QString::fromStdString(models.string());
  }

  // A candidate posed by its resting fit says so in the breakdown (Turn column "fit", its
  // shares in the tooltip); one posed by RANSAC gives the turn of its descriptors.
  void theBreakdownSaysWhichCandidateIsPosedByItsFit() {
    auto detections = std::make_shared<gts::detect::ViewDetections>();
    gts::detect::Cluster seg;
    seg.pixels = {0, 1, 2};
    seg.height = 0.1f;
    detections->segmentation.clusters.push_back(seg);
    gts::detect::ClusterResult r;
    gts::detect::CandidateResult byRansac, byFit;
    byRansac.objectId = 3;
    byRansac.ransac = 20;
    byRansac.siftAngle = 90;
    byFit.objectId = 5;
    byFit.ransac = 7;
    byFit.fitExplained = 0.9712;
    byFit.fitSeenThrough = 0.0126;
    r.candidates = {byRansac, byFit};
    r.decision.object = 0;
    r.decision.reason = "hand-made";
    detections->clusters.push_back(r);
    auto bundle = std::make_shared<gts::ui::ViewBundle>();
    bundle->detections = detections;
    gts::ui::HypothesisOverlay h;
    h.cluster = 0;
    h.objectId = 3;
    bundle->hypotheses.push_back(h);
    gts::ui::DetectionBreakdown dock;
    dock.show(bundle, 0);
    QCOMPARE(dock.tree()->topLevelItemCount(), 2);
    QCOMPARE(dock.tree()->topLevelItem(0)->text(8), QString::fromUtf8("90°"));
    QVERIFY(dock.tree()->topLevelItem(0)->toolTip(8).isEmpty());
    QCOMPARE(dock.tree()->topLevelItem(1)->text(8), QString("fit"));
    const QString tip = dock.tree()->topLevelItem(1)->toolTip(8);
    QVERIFY2(tip.contains(QLocale().toString(97.1, 'f', 1)) &&
                 tip.contains(QLocale().toString(1.3, 'f', 1)),
             qPrintable(tip));
  }

  void trainingIsAJobIntoAFolderOutsideTheDataset() {
    MainWindow w;
    QVERIFY(gts::uitest::openInWindow(w, dataset_));
    // Never into the dataset, never over a folder of the user's that holds no models.
    QSignalSpy failed(w.detection(), &DetectionController::trainFailed);
    w.detection()->trainModels(dataset_ + "/models");
    QCOMPARE(failed.count(), 1);
    QVERIFY2(w.lastError().contains("inside the dataset"), qPrintable(w.lastError()));
    w.detection()->trainModels(dataset_);
    QVERIFY(w.lastError().contains("inside the dataset") || w.lastError().contains("not empty"));
    // The default folder is in the user's cache, named after the dataset.
    QVERIFY(w.detection()->defaultModelsFolder().contains("/models/detect-ui-"));
    QVERIFY(!w.detection()->defaultModelsFolder().startsWith(dataset_));

    QSignalSpy trained(w.detection(), &DetectionController::modelsTrained);
    w.detection()->trainModels(models_);
    QVERIFY(rowNamed(*w.jobsBar(), "Training models"));
    // While it trains, a detection is refused (it would need the models being replaced).
    w.detection()->runDetection(Scope::View);
    QVERIFY2(w.lastError().contains("being trained"), qPrintable(w.lastError()));
    QVERIFY(trained.wait(240000));
    QVERIFY(fs::exists(fs::path(models_.toStdString()) / "models.json"));
    QCOMPARE(w.detection()->modelsFolder(), models_);
    QVERIFY(!rowNamed(*w.jobsBar(), "Training models"));
  }

  // Train models… opens its folder dialog in the dataset's cache folder, ready to choose (the
  // dialog shows existing folders only, and used to open in the working directory).
  void theTrainDialogOpensInTheDatasetsCacheFolder() {
    const QByteArray cacheBefore = qgetenv("XDG_CACHE_HOME");
    const fs::path cache = fs::path(GTS_TEST_TMP) / "detect-ui-cache";
    fs::remove_all(cache);
    // Set and restored while no window (and so no worker thread) exists.
    qputenv("XDG_CACHE_HOME", QByteArray::fromStdString(cache.string()));
    QString folder, opened;
    {
      MainWindow w;
      QVERIFY(gts::uitest::openInWindow(w, dataset_));
      folder = w.detection()->defaultModelsFolder();
      QVERIFY(folder.startsWith(QString::fromStdString(cache.string())));
      QTimer poll;
      int ticks = 0;
      connect(&poll, &QTimer::timeout, [&] {
        QWidget* modal = QApplication::activeModalWidget();
        if (auto* dialog = qobject_cast<QFileDialog*>(modal)) {
          opened = dialog->directory().absolutePath();
          dialog->reject();
        } else if (++ticks > 200 && modal) {
          modal->close();  // not Qt's own dialog (a platform theme's): give up after 10 s
        }
      });
      poll.start(50);
      w.action("actionTrainModels")->trigger();  // returns once the dialog is closed
      poll.stop();
      QVERIFY(!w.jobs()->running(JobKind::Train));  // rejected: nothing trained
    }
    if (cacheBefore.isNull())
      qunsetenv("XDG_CACHE_HOME");
    else
      qputenv("XDG_CACHE_HOME", cacheBefore);
    QCOMPARE(opened, QDir(folder).absolutePath());
  }

  void aViewsBreakdownMatchesTheCoreAndACandidateDrawsItsInliers() {
    MainWindow w;
    QVERIFY(detectTheFirstView(w));
    QVERIFY(w.detection()->hasUnsavedRun());
    QTRY_VERIFY_WITH_TIMEOUT(w.currentBundle() && w.currentBundle()->detections, 10000);
    const auto bundle = w.currentBundle();

    // The core's detector on the same view, with the same models: the same explanation.
    const auto dataset = gts::openDataset(dataset_.toStdString());
    const gts::detect::ModelSet models = gts::detect::readModelSet(models_.toStdString());
    const gts::detect::Detector detector(models);
    const auto view =
        dataset->view(std::size_t(bundle->sceneIndex), std::size_t(bundle->viewIndex));
    const gts::detect::ViewDetections core =
        detector.detect(gts::detect::detectionInput(*dataset, *view));
    const gts::detect::ViewDetections& shown = *bundle->detections;
    QCOMPARE(shown.clusters.size(), core.clusters.size());
    QVERIFY(!core.clusters.empty());
    int withCandidates = 0;
    for (std::size_t c = 0; c < core.clusters.size(); ++c) {
      QCOMPARE(shown.clusters[c].candidates.size(), core.clusters[c].candidates.size());
      QVERIFY(shown.clusters[c].decision.rule == core.clusters[c].decision.rule);
      for (std::size_t k = 0; k < core.clusters[c].candidates.size(); ++k) {
        QCOMPARE(shown.clusters[c].candidates[k].objectId, core.clusters[c].candidates[k].objectId);
        QCOMPARE(shown.clusters[c].candidates[k].ransac, core.clusters[c].candidates[k].ransac);
        QVERIFY(shown.clusters[c].candidates[k].verification ==
                core.clusters[c].candidates[k].verification);
      }
      withCandidates += core.clusters[c].decision.object >= 0;
    }
    QCOMPARE(int(bundle->hypotheses.size()), withCandidates);

    // The dock: selecting a hypothesis lists its cluster's candidates as the core ranks them.
    QVERIFY(!bundle->hypotheses.empty());
    w.selectHypothesis(0);
    gts::ui::DetectionBreakdown* dock = w.detectionBreakdown();
    const int cluster = bundle->hypotheses[0].cluster;
    QVERIFY(cluster >= 0);
    QCOMPARE(dock->cluster(), cluster);
    const auto& candidates = core.clusters[std::size_t(cluster)].candidates;
    QCOMPARE(dock->tree()->topLevelItemCount(), int(candidates.size()));
    for (int k = 0; k < int(candidates.size()); ++k) {
      QTreeWidgetItem* row = dock->tree()->topLevelItem(k);
      QCOMPARE(row->text(1).toInt(), candidates[std::size_t(k)].objectId);
      QCOMPARE(row->text(2).toInt(), candidates[std::size_t(k)].ransac);
      QCOMPARE(row->text(3).toInt(), candidates[std::size_t(k)].verification[0]);
      if (std::isfinite(candidates[std::size_t(k)].fitExplained)) {
        // Posed by its resting fit: said so, with the fit's shares.
        QCOMPARE(row->text(8), QString("fit"));
        QVERIFY(row->toolTip(8).contains("explains"));
      } else {
        QCOMPARE(row->text(8), QString::number(std::lround(candidates[std::size_t(k)].siftAngle)) +
                                   QString::fromUtf8("°"));
      }
      QCOMPARE(row->childCount(), gts::detect::kMetafeatures);
      for (int m = 0; m < gts::detect::kMetafeatures; ++m) {
        QVERIFY(row->child(m)->text(0).startsWith(gts::detect::metafeatureName(m)));
        QCOMPARE(row->child(m)->data(0, Qt::UserRole + 1).toDouble(),
                 candidates[std::size_t(k)].metafeatures[std::size_t(m)]);
      }
    }
    const auto& decision = core.clusters[std::size_t(cluster)].decision;
    QVERIFY2(dock->summary()->text().contains(QString::fromStdString(decision.reason)),
             qPrintable(dock->summary()->text()));
    // Its rule shows in the hypotheses table too.
    QVERIFY(w.hypothesisTable()->item(0, 6)->text().startsWith(decision.declared ? "declared"
                                                                                 : "rejected"));
    // Selecting a candidate draws its pose and one line per RANSAC inlier in both views.
    dock->selectCandidate(decision.object);
    const int inliers = int(candidates[std::size_t(decision.object)].inliers.size());
    QVERIFY(inliers > 0);
    QCOMPARE(w.cloudView()->candidateLineCount(), inliers);
    QVERIFY(w.imageView()->candidateLineCount() > 0);
    QVERIFY(w.imageView()->candidateLineCount() <= inliers);
    // The clusters as tinted masks in 2D, the detector's table plane in 3D.
    QCOMPARE(w.imageView()->clusterCount(), int(core.clusters.size()));
    QVERIFY(bundle->tablePlaneDetected);
    // Rejected best candidates can be hidden (and shown again).
    const int all = int(bundle->hypotheses.size());
    int rejected = 0;
    for (const auto& h : bundle->hypotheses)
      rejected += !h.declared;
    w.detection()->setShowRejected(false);
    QTRY_COMPARE_WITH_TIMEOUT(int(w.currentBundle()->hypotheses.size()), all - rejected, 10000);
    w.detection()->setShowRejected(true);
    QTRY_COMPARE_WITH_TIMEOUT(int(w.currentBundle()->hypotheses.size()), all, 10000);
  }

  // Detection -> Verification -> Global + physics: the run verifies the view as the core does,
  // the dock marks what it kept and gives the solution's reward, and the 2D view shows the
  // solution's depth against the observed.
  void theGlobalVerificationShowsInTheDockAndAsAResidual() {
    MainWindow w;
    QVERIFY(gts::uitest::openInWindow(w, dataset_));
    w.detection()->setModelsFolder(models_);
    auto* physics = w.findChild<QAction*>("actionVerifyMctsPhysics");
    QVERIFY(physics);
    physics->trigger();
    QVERIFY(w.detection()->physics());
    QVERIFY(w.detection()->verifyMethod() == gts::detect::VerifyMethod::Mcts);
    QSignalSpy finished(w.detection(), &DetectionController::detectionFinished);
    w.detection()->runDetection(Scope::View);
    QVERIFY(finished.wait(120000));
    QTRY_VERIFY_WITH_TIMEOUT(w.currentBundle() && w.currentBundle()->detections, 10000);
    const auto bundle = w.currentBundle();
    const gts::detect::ViewVerification& shown = bundle->detections->verification;
    QVERIFY(shown.ran);
    QVERIFY(shown.physics);

    // The core with the same settings decides the same.
    const auto dataset = gts::openDataset(dataset_.toStdString());
    const gts::detect::ModelSet models = gts::detect::readModelSet(models_.toStdString());
    gts::detect::DetectorParams params;
    params.verify.method = gts::detect::VerifyMethod::Mcts;
    params.verify.physics = true;
    gts::detect::Detector detector(models, params);
    detector.setMeshes([&](int id) { return dataset->mesh(id); });
    const auto view =
        dataset->view(std::size_t(bundle->sceneIndex), std::size_t(bundle->viewIndex));
    const gts::detect::ViewDetections core =
        detector.detect(gts::detect::detectionInput(*dataset, *view));
    QVERIFY(core.verification.solution == shown.solution);

    // The dock: a Verification column that marks the kept, and the solution's summary.
    gts::ui::HypothesisTable* table = w.hypothesisTable();
    QVERIFY(!table->isColumnHidden(3));
    int kept = 0;
    for (int r = 0; r < table->rowCount(); ++r)
      kept += table->item(r, 3)->text() == "kept";
    int inSolution = 0;
    for (int k : shown.solution)
      inSolution += k >= 0;
    QVERIFY(inSolution > 0);
    QCOMPARE(kept, inSolution);
    QVERIFY(table->verificationSummary()->isVisible());
    QVERIFY2(table->verificationSummary()->text().contains("reward") &&
                 table->verificationSummary()->text().contains("physics"),
             qPrintable(table->verificationSummary()->text()));

    // The residual of the whole solution: the kept objects and the table rendered.
    QVERIFY(!bundle->solutionDepth.empty());
    QVERIFY(cv::countNonZero(bundle->solutionDepth > 0) > 1000);
    auto* layer = w.findChild<QAction*>("actionLayerSolutionResidual");
    QVERIFY(layer);
    layer->trigger();
    QVERIFY(w.imageView()->layerVisible(gts::ui::ImageLayer::SolutionResidual));
    QVERIFY(w.imageView()->solutionResidualPixels() > 1000);

    // Back to none: the next run is not verified, and the column goes.
    w.findChild<QAction*>("actionVerifyNone")->trigger();
    QVERIFY(w.detection()->verifyMethod() == gts::detect::VerifyMethod::None);
    QVERIFY(!w.detection()->physics());
    finished.clear();
    w.detection()->runDetection(Scope::View);
    QVERIFY(finished.wait(120000));
    QTRY_VERIFY_WITH_TIMEOUT(w.currentBundle() && w.currentBundle()->detections &&
                                 !w.currentBundle()->detections->verification.ran,
                             10000);
    QVERIFY(w.currentBundle()->solutionDepth.empty());
    QVERIFY(table->isColumnHidden(3));
    QVERIFY(!table->verificationSummary()->isVisible());
  }

  void aDatasetRunLandsViewByViewWhileTheUserBrowsesAndCancelsWithin200ms() {
    MainWindow w;
    QVERIFY(gts::uitest::openInWindow(w, dataset_));
    w.detection()->setModelsFolder(models_);
    const int total = int(w.dataset()->viewCount());
    QSignalSpy landed(w.detection(), &DetectionController::viewsDetected);
    QSignalSpy finished(w.detection(), &DetectionController::detectionFinished);
    w.detection()->runDetection(Scope::Dataset);
    QWidget* row = rowNamed(*w.jobsBar(), "Detecting in the whole dataset");
    QVERIFY(row);
    QVERIFY(w.action("actionCancelDetection")->isEnabled());
    QVERIFY(landed.wait(120000));
    QVERIFY(finished.isEmpty());
    // The Dataset dock says which views are still to do while it runs.
    QCOMPARE(w.browser()->headerItem()->text(4), QString("Detected"));
    QVERIFY(countDetected(w, "queued") >= 1);
    // Browsing and editing go on while it runs.
    QSignalSpy shown(&w, &MainWindow::viewShown);
    w.showView(1, 1);
    QVERIFY(shown.wait(5000));
    QVERIFY(!w.currentBundle()->view->instances.empty());
    w.selectInstance(0);
    w.setSelectedLabel(gts::VisibilityLabel::Partial);
    QVERIFY(w.document()->instances(1, 1)[0].label == gts::VisibilityLabel::Partial);
    // Orbiting the 3D view too: a drag turns its camera and a frame is drawn.
    {
      gts::ui::CloudView* view = w.cloudView();
      double before[3], after[3];
      view->renderer()->GetActiveCamera()->GetPosition(before);
      const QPoint at(view->width() / 2, view->height() / 2);
      using gts::uitest::sendMouse;
      sendMouse(view, QEvent::MouseButtonPress, at, Qt::LeftButton);
      for (int dx = 10; dx <= 80; dx += 10)
        sendMouse(view, QEvent::MouseMove, at + QPoint(dx, dx / 4), Qt::LeftButton);
      sendMouse(view, QEvent::MouseButtonRelease, at + QPoint(80, 20), Qt::NoButton);
      view->renderNow();
      view->renderer()->GetActiveCamera()->GetPosition(after);
      QVERIFY(
          Eigen::Vector3d(after[0] - before[0], after[1] - before[1], after[2] - before[2]).norm() >
          1e-3);
    }
    // Cancel on the job's own row: the job ends within 200 ms, and the views done stay.
    QVERIFY(finished.isEmpty());
    QElapsedTimer clock;
    clock.start();
    row->findChild<QPushButton*>("JobCancel")->click();
    QTRY_COMPARE_WITH_TIMEOUT(finished.count(), 1, 5000);
    const qint64 ms = clock.elapsed();
    qInfo("cancel took %lld ms", ms);
    QVERIFY2(ms <= 200, qPrintable(QString("cancel took %1 ms").arg(ms)));
    // The job ends at once in the window; its worker stops at its next cancel check, at most
    // the detector's longest stretch without one later (bench_detect measures it: 0.16 s). Here
    // it must at least not run on to the end of the dataset (sanitizer builds run many times
    // slower, hence the wide bound).
    QTRY_COMPARE_WITH_TIMEOUT(w.jobs()->lane(JobKind::Detect)->activeThreadCount(), 0, 30000);
    qInfo("the worker stopped %lld ms after Cancel", clock.elapsed());
    const int done = finished.first().at(0).toInt();
    QCOMPARE(finished.first().at(1).toInt(), total);
    if (done < total) {
      QVERIFY(finished.first().at(2).toBool());
      QVERIFY(w.statusBar()->currentMessage().contains("cancelled"));
    }
    QVERIFY(done >= 1);
    QCOMPARE(int(w.detection()->hypotheses()->viewCount()), done);
    // The partial results are marked: the views done show their detections, the others that
    // the run was cancelled before them.
    QCOMPARE(countDetected(w, "queued"), 0);
    QCOMPARE(countDetected(w, "cancelled"), total - done);
    QCOMPARE(countDetected(w, QString()), 0);
    const auto& firstScene = w.dataset()->scenes()[0];
    for (int v = 0; v < int(firstScene.views.size()); ++v) {
      const QString text = w.browser()->topLevelItem(0)->child(v)->text(4);
      if (w.detection()->breakdown(firstScene.id, firstScene.views[std::size_t(v)].id)) {
        int declared = 0;
        for (const auto& h : w.detection()->hypotheses()->forView(
                 firstScene.id, firstScene.views[std::size_t(v)].id))
          declared += h.declared;
        QCOMPARE(text, QString::number(declared));
      } else {
        QCOMPARE(text, QString("cancelled"));
      }
    }
    QVERIFY(!w.detection()->isDetecting());
    QVERIFY(!w.action("actionCancelDetection")->isEnabled());

    // A scene run replaces just that scene's views: the other views keep what the cancelled
    // run gave them (the same breakdowns, not copies), and scene 0's are all new.
    std::map<std::pair<int, int>, const gts::detect::ViewDetections*> before;
    for (const auto& scene : w.dataset()->scenes())
      for (const auto& v : scene.views)
        before[{scene.id, v.id}] = w.detection()->breakdown(scene.id, v.id).get();
    finished.clear();
    w.showView(0, 0);
    QVERIFY(shown.wait(5000));
    w.detection()->runDetection(Scope::Scene);
    QVERIFY(finished.wait(240000));
    QCOMPARE(finished.first().at(0).toInt(), int(w.dataset()->scenes()[0].views.size()));
    for (const auto& scene : w.dataset()->scenes())
      for (const auto& v : scene.views) {
        const auto* now = w.detection()->breakdown(scene.id, v.id).get();
        const auto* was = before[std::make_pair(scene.id, v.id)];
        if (scene.id == w.dataset()->scenes()[0].id) {
          QVERIFY(now);
          QVERIFY(now != was);
        } else {
          QCOMPARE(now, was);
        }
      }
    // The scene run reached every view of its scene: none of them is marked cancelled now.
    for (int v = 0; v < w.browser()->topLevelItem(0)->childCount(); ++v)
      QVERIFY(w.browser()->topLevelItem(0)->child(v)->text(4) != "cancelled");
  }

  void anExportAndADetectionRunAtOnceEachWithItsOwnCancel() {
    MainWindow w;
    QVERIFY(gts::uitest::openInWindow(w, dataset_));
    w.detection()->setModelsFolder(models_);
    QSignalSpy finished(w.detection(), &DetectionController::detectionFinished);
    QSignalSpy exported(&w, &MainWindow::exported);
    w.detection()->runDetection(Scope::Dataset);
    const fs::path out = fs::path(GTS_TEST_TMP) / "detect-ui-export";
    fs::remove_all(out);
    w.exportCorrected(QString::fromStdString(out.string()), true, false, false);
    QWidget* detecting = rowNamed(*w.jobsBar(), "Detecting");
    QVERIFY(detecting);
    QVERIFY(w.jobs()->running(JobKind::Export));
    QWidget* exporting = rowNamed(*w.jobsBar(), "Exporting");
    QVERIFY(exporting);
    QVERIFY(exporting->findChild<QPushButton*>("JobCancel"));
    detecting->findChild<QPushButton*>("JobCancel")->click();
    QTRY_COMPARE_WITH_TIMEOUT(finished.count(), 1, 5000);
    QVERIFY(finished.first().at(2).toBool());
    // The export was not touched by that Cancel.
    QVERIFY(exported.wait(120000));
    QVERIFY(fs::exists(out / "willow"));

    // The other way round: cancelling the export on its own row leaves the detection running,
    // and the run ends complete.
    finished.clear();
    QSignalSpy exportFailed(&w, &MainWindow::exportFailed);
    const fs::path second = fs::path(GTS_TEST_TMP) / "detect-ui-export-cancelled";
    fs::remove_all(second);
    w.detection()->runDetection(Scope::Dataset);
    w.exportCorrected(QString::fromStdString(second.string()), true, false, false);
    exporting = rowNamed(*w.jobsBar(), "Exporting");
    QVERIFY(exporting);
    exporting->findChild<QPushButton*>("JobCancel")->click();
    QVERIFY(exportFailed.wait(60000));
    QVERIFY2(exportFailed.first().at(0).toString().contains("cancelled"),
             qPrintable(exportFailed.first().at(0).toString()));
    QVERIFY(!fs::exists(second));
    QVERIFY(w.detection()->isDetecting());
    QVERIFY(rowNamed(*w.jobsBar(), "Detecting"));
    QVERIFY(finished.wait(240000));
    QCOMPARE(finished.first().at(0).toInt(), int(w.dataset()->viewCount()));
    QVERIFY(!finished.first().at(2).toBool());
  }

  void savingResultsAsRunsInTheBackgroundAndRefusesASecondSaveMeanwhile() {
    MainWindow w;
    QVERIFY(detectTheFirstView(w));
    QVERIFY(w.detection()->hasUnsavedRun());
    const int sceneId = w.currentBundle()->view->sceneId, viewId = w.currentBundle()->view->viewId;
    const fs::path csv = fs::path(GTS_TEST_TMP) / "detect-ui-saved-as.csv";
    fs::remove(csv);
    fs::remove(gts::detect::breakdownFileOf(csv));

    QSignalSpy saved(w.detection(), &DetectionController::resultsSaved);
    QSignalSpy failed(w.detection(), &DetectionController::saveFailed);
    w.detection()->saveResultsInBackground(QString::fromStdString(csv.string()));
    // Back at once: a job writes the files (one row in the status bar) while the window goes on.
    QVERIFY(w.jobs()->running(gts::ui::JobKind::SaveResults));
    QCOMPARE(saved.count(), 0);
    w.detection()->saveResultsInBackground(QString(GTS_TEST_TMP) + "/detect-ui-other.csv");
    QCOMPARE(failed.count(), 1);
    QVERIFY2(failed.first().at(0).toString().contains("another save is running"),
             qPrintable(failed.first().at(0).toString()));

    QVERIFY(saved.wait(60000));
    QVERIFY(!w.jobs()->running(gts::ui::JobKind::SaveResults));
    QVERIFY(!w.detection()->hasUnsavedRun());
    QCOMPARE(w.detection()->resultFiles(),
             QStringList{QFileInfo(QString::fromStdString(csv.string())).absoluteFilePath()});
    QVERIFY(!fs::exists(fs::path(GTS_TEST_TMP) / "detect-ui-other.csv"));
    // What was written is the run: its breakdown reads back view for view.
    const gts::detect::DetectionRun back =
        gts::detect::readDetectionBreakdown(gts::detect::breakdownFileOf(csv));
    QCOMPARE(back.views.size(), std::size_t(1));
    const auto view = back.views.find({sceneId, viewId});
    QVERIFY(view != back.views.end());
    QCOMPARE(view->second->clusters.size(),
             w.detection()->breakdown(sceneId, viewId)->clusters.size());
  }

  void aRunSurvivesSavingAndReopeningTheProject() {
    const QString project = QString(GTS_TEST_TMP) + "/detect-ui.gtsproj";
    int sceneId = 0, viewId = 0;
    std::size_t clusters = 0;
    {
      MainWindow w;
      QVERIFY(detectTheFirstView(w));
      sceneId = w.currentBundle()->view->sceneId;
      viewId = w.currentBundle()->view->viewId;
      clusters = w.detection()->breakdown(sceneId, viewId)->clusters.size();
      QVERIFY(w.saveProject(project));
      QVERIFY(!w.detection()->hasUnsavedRun());
      QVERIFY(fs::exists(fs::path(GTS_TEST_TMP) / "detect-ui.detections.csv"));
      QVERIFY(fs::exists(fs::path(GTS_TEST_TMP) / "detect-ui.detections.json"));
    }
    MainWindow w;
    w.setErrorDialogsEnabled(false);
    w.show();
    QSignalSpy imported(&w, &MainWindow::hypothesesImported);
    w.openProject(project);
    QVERIFY(imported.wait(60000));
    const auto back = w.detection()->breakdown(sceneId, viewId);
    QVERIFY(back);
    QCOMPARE(back->clusters.size(), clusters);
    QCOMPARE(w.detection()->modelsFolder(), models_);  // the project keeps the models chosen
    QTRY_VERIFY_WITH_TIMEOUT(w.currentBundle() && w.currentBundle()->detections, 10000);
  }
};

int main(int argc, char** argv) {
  QSurfaceFormat::setDefaultFormat(QVTKOpenGLNativeWidget::defaultFormat());
  QApplication app(argc, argv);
  DetectionTest test;
  return QTest::qExec(&test, argc, argv);
}

#include "test_detection.moc"
