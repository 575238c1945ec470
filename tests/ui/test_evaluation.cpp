// The evaluation dashboard and the failure browser on real widgets: a dataset run of the built-in
// detector evaluated from the Evaluation menu as a background job; the dashboard's table agrees
// with the core's evaluation of the same run, its charts and confusion table are filled; the
// failure browser lists the failures of imported results, filters them, and selecting one shows
// its view with the missed instance or the false positive selected in both views.
#include <QVTKOpenGLNativeWidget.h>
#include <QAction>
#include <QComboBox>
#include <QDockWidget>
#include <QSignalSpy>
#include <QSurfaceFormat>
#include <QTabWidget>
#include <QTableWidget>
#include <QtCharts/QAbstractSeries>
#include <QtCharts/QBarSeries>
#include <QtCharts/QBarSet>
#include <QtCharts/QChart>
#include <QtCharts/QChartView>
#include <QtTest>
#include <cmath>
#include <filesystem>

#include "gts/dataset/dataset.h"
#include "gts/detect/blend.h"
#include "gts/detect/breakdown.h"
#include "gts/detect/models.h"
#include "gts/detect/occlusions.h"
#include "gts/detect/params.h"
#include "gts/detect/training.h"
#include "gts/eval/method_evaluation.h"
#include "gts/io/bop_results.h"
#include "gts/io/open_dataset.h"
#include "gts/ui/cloud_view.h"
#include "gts/ui/detection_breakdown.h"
#include "gts/ui/detection_controller.h"
#include "gts/ui/evaluation_controller.h"
#include "gts/ui/evaluation_dashboard.h"
#include "gts/ui/evaluation_report.h"
#include "gts/ui/failure_browser.h"
#include "gts/ui/image_view.h"
#include "gts/ui/main_window.h"
#include "gts/ui/navigation_controller.h"
#include "gts/ui/view_bundle.h"
#include "ui_test_support.h"

namespace fs = std::filesystem;
using gts::ui::DetectionController;
using gts::ui::EvaluationController;
using gts::ui::MainWindow;

class EvaluationTest : public QObject {
  Q_OBJECT
 private:
  QString dataset_, models_;

  // A window with the dataset open and the detector run on every view.
  bool detectAll(MainWindow& w) {
    if (!gts::uitest::openInWindow(w, dataset_)) return false;
    w.detection()->setModelsFolder(models_);
    QSignalSpy finished(w.detection(), &DetectionController::detectionFinished);
    w.detection()->runDetection(DetectionController::Scope::Dataset);
    return finished.wait(240000);
  }

  bool evaluate(MainWindow& w) {
    QSignalSpy done(w.evaluation(), &EvaluationController::evaluated);
    auto* action = w.findChild<QAction*>("actionEvaluateMethods");
    if (!action) return false;
    action->trigger();
    return done.wait(240000);
  }

 private Q_SLOTS:
  void initTestCase() {
    gts::SynthOptions o = gts::SynthOptions::small();
    o.objects = 3;
    o.imposters = 1;
    o.scenes = 3;
    o.viewsPerScene = 2;
    o.trainingViews = 16;
    dataset_ = gts::uitest::syntheticDataset("evaluation-ui", o);
    // Models and a blender made by the core, as `gtstudio-cli train --blender` makes them.
    const fs::path models = fs::path(GTS_TEST_TMP) / "evaluation-ui-models";
    fs::remove_all(models);
    const auto dataset = gts::openDataset(dataset_.toStdString());
    gts::NullProgress progress;
    const gts::detect::TrainingRun run = gts::detect::trainModels(*dataset, {}, progress);
    gts::detect::writeModelSet(run.models, models, false);
    const gts::detect::Detector detector(run.models);
    gts::detect::OcclusionParams op;
    op.viewsPerObject = 3;
    op.occlusionsPerView = 2;
    const auto sim = gts::detect::simulateOcclusions(*dataset, detector, op, progress);
    gts::detect::BlenderSet set;
    set.modelsHash = run.models.inputHash;
    for (auto m :
         {gts::detect::BlendMethod::Scores, gts::detect::BlendMethod::ScoresAndMetafeatures})
      (m == gts::detect::BlendMethod::Scores ? set.scores : set.scoresAndMetafeatures) =
          gts::detect::trainBlender(m, gts::detect::blendExamples(m, sim.samples));
    gts::detect::writeBlenderSet(set, gts::detect::blenderFileOf(models));
    models_ = QString::fromStdString(models.string());
  }

  void theDashboardAgreesWithTheCoreAndFillsItsCharts() {
    MainWindow w;
    QVERIFY(detectAll(w));
    QVERIFY(evaluate(w));
    auto* dock = w.findChild<QDockWidget*>("EvaluationDock");
    QVERIFY(dock && dock->isVisible());
    const auto report = w.evaluation()->report();
    QVERIFY(report);
    QCOMPARE(int(report->methods.size()), 9);

    // The core on the same run and labels: the same figures.
    const auto run = w.detection()->currentRun();
    QVERIFY(run);
    const auto dataset = gts::openDataset(dataset_.toStdString());
    gts::MethodEvaluationOptions options;
    options.match.modelCentres = gts::modelCentresOf(*dataset);
    options.rules = gts::detect::parseDetectorParams(run->paramsJson, "run").rules;
    const auto blenders =
        gts::detect::readBlenderSet(gts::detect::blenderFileOf(models_.toStdString()));
    gts::NullProgress progress;
    const gts::InstancesOf instancesOf = [&](std::size_t s, std::size_t v) {
      return dataset->instances(s, v);
    };
    const auto core =
        gts::evaluateMethods(*dataset, instancesOf, *run, &blenders, options, progress);
    QCOMPARE(core.size(), report->methods.size());

    gts::ui::EvaluationDashboard* dash = w.dashboard();
    QTableWidget* table = dash->methodTable();
    QCOMPARE(table->rowCount(), 9);
    QCOMPARE(table->item(0, 0)->text(), QString("Willow [no blending]"));
    QCOMPARE(table->item(5, 0)->text(), QString("Willow-Vis [blending+mf]"));
    // Row 3k+m is label set k, method m; core's order is method, then label set.
    for (int row = 0; row < 9; ++row) {
      const auto& c = core[std::size_t((row % 3) * 3 + row / 3)];
      QCOMPARE(table->item(row, 4)->text().toInt(), c.total.truePositives);
      QCOMPARE(table->item(row, 5)->text().toInt(), c.total.falsePositives);
      QCOMPARE(table->item(row, 6)->text().toInt(), c.total.falseNegatives);
    }
    // Per scene: one bar set per method over the three scenes.
    auto* bars =
        qobject_cast<QtCharts::QBarSeries*>(dash->sceneChart()->chart()->series().value(0));
    QVERIFY(bars);
    QCOMPARE(bars->count(), 3);
    QCOMPARE(bars->barSets().first()->count(), 3);
    QCOMPARE(dash->curveChart()->chart()->series().size(), 3);
    QCOMPARE(dash->confusionTable()->rowCount(), 4);  // 3 objects and "missed"
    QCOMPARE(dash->poseTable()->rowCount(), 3);
    QVERIFY(!dash->visibilityChart()->chart()->series().isEmpty());
    // Another label set redraws the charts for it.
    dash->setLabelSet(gts::LabelSet::Twenty);
    QVERIFY(dash->sceneChart()->chart()->title().contains("Willow-20"));
    QCOMPARE(dash->tabs()->count(), 6);
  }

  void theMethodMenuRunsTheDetectorWithBlending() {
    MainWindow w;
    QVERIFY(gts::uitest::openInWindow(w, dataset_));
    w.detection()->setModelsFolder(models_);
    auto* mf = w.findChild<QAction*>("actionMethodBlendingMf");
    QVERIFY(mf);
    mf->trigger();
    QVERIFY(w.detection()->method() == gts::detect::BlendMethod::ScoresAndMetafeatures);
    QVERIFY(mf->isChecked());
    QVERIFY(!w.findChild<QAction*>("actionMethodNone")->isChecked());
    QSignalSpy finished(w.detection(), &DetectionController::detectionFinished);
    w.detection()->runDetection(DetectionController::Scope::View);
    QVERIFY(finished.wait(120000));
    QTRY_VERIFY_WITH_TIMEOUT(w.currentBundle() && w.currentBundle()->detections, 10000);
    const auto& d = *w.currentBundle()->detections;
    QVERIFY(!d.clusters.empty());
    for (const auto& c : d.clusters) {
      QVERIFY(c.decision.rule != gts::detect::Rule::RatioTest);
      for (const auto& k : c.candidates)
        QVERIFY(std::isfinite(k.blended));
    }
    // Its hypotheses are scored by the blended score.
    const auto set = w.detection()->hypotheses();
    for (const auto& [key, hyps] : set->byView())
      for (const gts::Hypothesis& h : hyps)
        QCOMPARE(h.score, h.modalityScores.at("blended"));

    // Without a blender beside the models, a blending run fails and says what to do.
    const fs::path bare = fs::path(GTS_TEST_TMP) / "evaluation-ui-bare-models";
    fs::remove_all(bare);
    fs::copy(models_.toStdString(), bare, fs::copy_options::recursive);
    fs::remove(gts::detect::blenderFileOf(bare));
    w.detection()->setModelsFolder(QString::fromStdString(bare.string()));
    QSignalSpy failed(w.detection(), &DetectionController::detectionFailed);
    w.detection()->runDetection(DetectionController::Scope::View);
    QVERIFY(failed.wait(60000));
    QVERIFY2(failed.first().at(0).toString().contains("blender"),
             qPrintable(failed.first().at(0).toString()));
  }

  void selectingAFailureSelectsItInBothViews() {
    // Results made from the ground truth with one detection moved 10 cm: one false positive and
    // one missed instance for certain (imported: no breakdown, so the methods are not compared).
    const auto dataset = gts::openDataset(dataset_.toStdString());
    gts::HypothesisSet set;
    int moved = 0;
    for (std::size_t s = 0; s < dataset->scenes().size(); ++s)
      for (std::size_t v = 0; v < dataset->scenes()[s].views.size(); ++v) {
        const auto& scene = dataset->scenes()[s];
        std::vector<gts::Hypothesis> hyps;
        for (const gts::GtInstance& g : dataset->instances(s, v)) {
          gts::Hypothesis h;
          h.sceneId = scene.id;
          h.viewId = scene.views[v].id;
          h.objectId = g.objectId;
          h.pose = g.pose;
          h.score = 1;
          if (moved++ == 0) h.pose = Eigen::Translation3d(0.1, 0, 0) * h.pose;
          hyps.push_back(h);
        }
        set.setView(scene.id, scene.views[v].id, std::move(hyps));
      }
    const fs::path csv = fs::path(GTS_TEST_TMP) / "evaluation-ui-moved.csv";
    gts::writeBopResults(csv, set);

    MainWindow w;
    QVERIFY(gts::uitest::openInWindow(w, dataset_));
    QSignalSpy imported(w.detection(), &DetectionController::hypothesesImported);
    w.detection()->importResults(QString::fromStdString(csv.string()));
    QVERIFY(imported.count() == 1 || imported.wait(20000));
    QVERIFY(evaluate(w));
    QVERIFY(w.evaluation()->report()->methods.empty());
    QVERIFY(!w.evaluation()->report()->methodsNote.isEmpty());
    gts::ui::FailureBrowser* browser = w.failureBrowser();
    QVERIFY(browser->rows() >= 2);
    int thumbnails = 0;
    for (int r = 0; r < browser->rows(); ++r)
      thumbnails += !browser->table()->item(r, 0)->icon().isNull();
    QVERIFY2(2 * thumbnails >= browser->rows(), "most failures have a thumbnail crop");
    // Filters: by kind, and by visible fraction.
    browser->setKind(int(gts::Failure::Kind::FalseNegative));
    QVERIFY(browser->rows() >= 1);
    for (int r = 0; r < browser->rows(); ++r)
      QVERIFY(browser->failureAt(r).kind == gts::Failure::Kind::FalseNegative);
    const gts::Failure missed = browser->failureAt(0);
    browser->setVisibleRange(0, 0);
    for (int r = 0; r < browser->rows(); ++r)
      QVERIFY(browser->failureAt(r).visibleFraction <= 1e-9);
    browser->setVisibleRange(0, 1);
    browser->setObject(missed.objectId);
    QVERIFY(browser->rows() >= 1);
    for (int r = 0; r < browser->rows(); ++r)
      QCOMPARE(browser->failureAt(r).objectId, missed.objectId);
    browser->setObject(0);

    // The missed instance: its view is shown with it selected in both views.
    browser->selectRow(0);
    QTRY_VERIFY_WITH_TIMEOUT(w.currentBundle() &&
                                 w.currentBundle()->view->sceneId == missed.sceneId &&
                                 w.currentBundle()->view->viewId == missed.viewId &&
                                 w.selectedInstance() == missed.index,
                             10000);
    QCOMPARE(w.imageView()->selectedInstance(), missed.index);
    QCOMPARE(w.cloudView()->selectedInstance(), missed.index);

    // The false positive: its hypothesis selected in both views, its breakdown dock in front.
    browser->setKind(int(gts::Failure::Kind::FalsePositive));
    QCOMPARE(browser->rows(), 1);
    const gts::Failure fp = browser->failureAt(0);
    QVERIFY2(QString::fromStdString(fp.why).contains("cm away"), fp.why.c_str());
    browser->selectRow(0);
    QTRY_VERIFY_WITH_TIMEOUT(w.currentBundle() && w.currentBundle()->view->sceneId == fp.sceneId &&
                                 w.currentBundle()->view->viewId == fp.viewId &&
                                 w.selectedHypothesis() >= 0,
                             10000);
    const auto bundle = w.currentBundle();
    QCOMPARE(bundle->hypotheses[std::size_t(w.selectedHypothesis())].setIndex, fp.index);
    QCOMPARE(w.imageView()->selectedHypothesis(), w.selectedHypothesis());
    QCOMPARE(w.cloudView()->selectedHypothesis(), w.selectedHypothesis());
    auto* hypothesesDock = w.findChild<QDockWidget*>("HypothesesDock");
    QVERIFY(hypothesesDock && hypothesesDock->isVisible());

    // A failure chosen while the view's new bundle is still being built (the results were just
    // replaced): the hypothesis is selected in the bundle that lands, not lost with the old one.
    bool chosenWhileBuilding = false;
    const auto chooseTheFalsePositive = [&] {
      chosenWhileBuilding =
          w.navigation()->showPending(w.currentBundle()->sceneIndex, w.currentBundle()->viewIndex);
      browser->setKind(int(gts::Failure::Kind::FalseNegative));
      browser->setKind(int(gts::Failure::Kind::FalsePositive));  // refilled: no row is current
      browser->selectRow(0);
    };
    const auto chosen = connect(w.detection(), &DetectionController::hypothesesImported, browser,
                                chooseTheFalsePositive);
    QSignalSpy shown(&w, &MainWindow::viewShown);
    imported.clear();
    w.detection()->importResults(QString::fromStdString(csv.string()));
    QVERIFY(imported.wait(20000));
    disconnect(chosen);
    QVERIFY(chosenWhileBuilding);
    QVERIFY(shown.count() == 1 || shown.wait(20000));
    QVERIFY(w.currentBundle() != bundle);
    QVERIFY(w.selectedHypothesis() >= 0);
    QCOMPARE(w.currentBundle()->hypotheses[std::size_t(w.selectedHypothesis())].setIndex, fp.index);

    // Chosen while the user is on the way to another view: selected in this one at once, and the
    // request does not outlive it (coming back later selects nothing by itself).
    const int scene = w.currentBundle()->sceneIndex, view = w.currentBundle()->viewIndex;
    w.selectHypothesis(-1);
    shown.clear();
    w.navigation()->stepView(+1);
    QVERIFY(w.navigation()->showPending(w.navigation()->currentScene(),
                                        w.navigation()->currentViewIndex()));
    chooseTheFalsePositive();
    QVERIFY(!w.navigation()->showPending(scene, view));
    QVERIFY(shown.count() == 1 || shown.wait(20000));
    QVERIFY(w.currentBundle()->sceneIndex != scene || w.currentBundle()->viewIndex != view);
    shown.clear();
    w.navigation()->showView(scene, view);
    QVERIFY(shown.count() == 1 || shown.wait(20000));
    QCOMPARE(w.selectedHypothesis(), -1);
  }
};

int main(int argc, char** argv) {
  QSurfaceFormat::setDefaultFormat(QVTKOpenGLNativeWidget::defaultFormat());
  QApplication app(argc, argv);
  EvaluationTest test;
  return QTest::qExec(&test, argc, argv);
}

#include "test_evaluation.moc"
