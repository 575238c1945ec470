// Adding, deleting and promoting instances in the window (Edit menu): each one undoable step
// over every view of the scene, the added instance placed at the clicked point and snapped, the
// promoted detections ground truth, and the change log and the export's summary listing them.
#include <QVTKOpenGLNativeWidget.h>
#include <QAction>
#include <QSignalSpy>
#include <QSurfaceFormat>
#include <QUndoStack>
#include <QtTest>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "gts/annotate/document.h"
#include "gts/dataset/dataset.h"
#include "gts/dataset/hypothesis.h"
#include "gts/io/bop_results.h"
#include "gts/io/mesh_io.h"
#include "gts/io/open_dataset.h"
#include "gts/ui/detection_controller.h"
#include "gts/ui/instance_edit_controller.h"
#include "gts/ui/main_window.h"
#include "gts/ui/project_controller.h"
#include "gts/ui/view_bundle.h"
#include "ui_test_support.h"

namespace fs = std::filesystem;
using gts::ui::MainWindow;

namespace {
int countIn(const MainWindow& w, std::size_t scene, std::size_t view, int objectId) {
  int n = 0;
  for (const gts::GtInstance& g : w.document()->instances(scene, view))
    n += g.objectId == objectId;
  return n;
}

// The middle of instance i's visible pixels in the view shown.
QPoint visibleMiddle(const gts::ui::ViewBundle& b, int i) {
  const cv::Mat& m = b.visibility->instances[std::size_t(i)].maskVisib;
  long sx = 0, sy = 0, n = 0;
  for (int y = 0; y < m.rows; ++y)
    for (int x = 0; x < m.cols; ++x)
      if (m.at<uchar>(y, x)) sx += x, sy += y, ++n;
  return n ? QPoint(int(sx / n), int(sy / n)) : QPoint(-1, -1);
}

std::string fileText(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}
}  // namespace

class InstanceEditsTest : public QObject {
  Q_OBJECT
 private:
  QString dataset_;

 private Q_SLOTS:
  void initTestCase() {
    gts::SynthOptions o = gts::SynthOptions::small();
    o.scenes = 1;
    o.viewsPerScene = 3;
    dataset_ = gts::uitest::syntheticDataset("instance-edits", o);
  }

  void deleteThenAddBackByAClickAndSnap() {
    MainWindow w;
    QVERIFY(gts::uitest::openInWindow(w, dataset_));
    const auto bundle = w.currentBundle();
    QVERIFY(bundle->view->cameraToScene);
    // The most visible instance: easy to click on.
    int best = 0;
    for (int i = 0; i < int(bundle->autoFraction.size()); ++i)
      if (bundle->autoFraction[std::size_t(i)] > bundle->autoFraction[std::size_t(best)]) best = i;
    const gts::GtInstance gt = bundle->view->instances[std::size_t(best)];
    const QPoint click = visibleMiddle(*bundle, best);
    QVERIFY(click.x() >= 0);
    const int object = gt.objectId;
    const int in0 = countIn(w, 0, 0, object), in1 = countIn(w, 0, 1, object);

    // Delete: gone from every view of the scene, in one undo step.
    QSignalSpy shown(&w, &MainWindow::viewShown);
    w.selectInstance(best);
    const int steps = w.undoStack()->count();
    w.action("actionDeleteInstance")->trigger();
    QCOMPARE(countIn(w, 0, 0, object), in0 - 1);
    QCOMPARE(countIn(w, 0, 1, object), in1 - 1);
    QCOMPARE(w.undoStack()->count(), steps + 1);
    QVERIFY(shown.wait(60000));

    // Add it back: the object, then a click on where it is; it is selected and snapped.
    QSignalSpy snapped(&w, &MainWindow::snapped);
    QVERIFY(w.instanceEdits()->startAdding(object));
    QVERIFY(w.instanceEdits()->isAdding());
    QVERIFY(w.instanceEdits()->placeAt(click.x(), click.y()));
    QCOMPARE(countIn(w, 0, 0, object), in0);
    QCOMPARE(countIn(w, 0, 1, object), in1);  // added to the scene's other views too
    QCOMPARE(w.undoStack()->count(), steps + 2);
    QVERIFY(snapped.wait(120000));
    QVERIFY(snapped.first().at(0).toBool());
    const auto key = w.document()->keys(0, 0)[std::size_t(w.selectedInstance())];
    QCOMPARE(key.objectId, object);
    // Snapped from a click near the true place: within 2 cm of it.
    const Eigen::Vector3d placed =
        w.document()->instances(0, 0)[std::size_t(w.selectedInstance())].pose.translation();
    qInfo("added %.1f mm from the true pose", (placed - gt.pose.translation()).norm() * 1000);
    QVERIFY((placed - gt.pose.translation()).norm() < 0.02);

    // The change log has the removal and the additions, and the export's summary lists them.
    const auto& log = w.document()->changeLog().entries();
    bool removed = false, added = false;
    for (const auto& e : log) {
      removed = removed || e.change.newValue == "removed";
      added = added || e.change.newValue.rfind("added", 0) == 0;
    }
    QVERIFY(removed && added);
    const fs::path out = fs::path(GTS_TEST_TMP) / "instance-edits-export";
    fs::remove_all(out);
    QSignalSpy exported(&w, &MainWindow::exported);
    w.exportCorrected(QString::fromStdString(out.string()), true, false, false);
    QVERIFY(exported.wait(180000));
    const std::string changes = fileText(out / "changes.csv");
    QVERIFY(changes.find("removed") != std::string::npos);
    QVERIFY(changes.find("added") != std::string::npos);

    // Undo takes the snap back, then the addition out of both views, in one step.
    QCOMPARE(w.undoStack()->count(), steps + 3);  // delete, add, snap
    w.undoStack()->undo();
    QCOMPARE(countIn(w, 0, 0, object), in0);
    w.undoStack()->undo();
    QCOMPARE(countIn(w, 0, 0, object), in0 - 1);
    QCOMPARE(countIn(w, 0, 1, object), in1 - 1);
  }

  void promoteAHypothesisAndAViewsDeclaredDetections() {
    MainWindow w;
    QVERIFY(gts::uitest::openInWindow(w, dataset_));
    const auto bundle = w.currentBundle();
    // Detections at two ground-truth poses of the view, imported as a results file; the
    // instances they match are deleted first, so promoting them makes them ground truth again.
    gts::HypothesisSet set;
    for (int i : {0, 1}) {
      gts::Hypothesis h;
      h.sceneId = bundle->view->sceneId;
      h.viewId = bundle->view->viewId;
      h.objectId = bundle->view->instances[std::size_t(i)].objectId;
      h.pose = bundle->view->instances[std::size_t(i)].pose;
      h.score = 1.0 - 0.1 * i;
      set.add(h);
    }
    const fs::path csv = fs::path(GTS_TEST_TMP) / "instance-edits-results.csv";
    gts::writeBopResults(csv, set);
    const int before = int(w.document()->instances(0, 0).size());
    QSignalSpy shown(&w, &MainWindow::viewShown);
    for (int k = 0; k < 2; ++k) {
      w.selectInstance(0);
      w.action("actionDeleteInstance")->trigger();
      QVERIFY(shown.wait(60000));
    }
    QCOMPARE(int(w.document()->instances(0, 0).size()), before - 2);
    QSignalSpy imported(&w, &MainWindow::hypothesesImported);
    w.importResults(QString::fromStdString(csv.string()));
    QVERIFY(imported.wait(60000));
    QTRY_COMPARE_WITH_TIMEOUT(int(w.currentBundle()->hypotheses.size()), 2, 10000);

    const int steps = w.undoStack()->count();
    w.selectHypothesis(0);
    w.action("actionPromoteHypothesis")->trigger();
    QCOMPARE(int(w.document()->instances(0, 0).size()), before - 1);
    QCOMPARE(w.undoStack()->count(), steps + 1);
    QVERIFY(shown.wait(60000));
    // The whole view's declared detections: only the one not yet promoted is added.
    w.action("actionPromoteDeclared")->trigger();
    QCOMPARE(int(w.document()->instances(0, 0).size()), before);
    QCOMPARE(w.undoStack()->count(), steps + 2);
    for (const auto& g : w.document()->instances(0, 0))
      if (g.provenance == gts::Provenance::Manual)
        QVERIFY(g.label == gts::VisibilityLabel::Visible);
    w.undoStack()->undo();
    QCOMPARE(int(w.document()->instances(0, 0).size()), before - 1);
  }
  void realCloudsAnnotatedFromScratchWithAttachedModels() {
    // A folder of real Kinect clouds has no objects: File -> Attach models gives it a folder of
    // meshes, an instance is added on the cloud, and the export holds it.
    namespace fs = std::filesystem;
    const fs::path models = fs::path(GTS_TEST_TMP) / "attach-models";
    fs::remove_all(models);
    fs::create_directories(models);
    gts::Mesh box;
    box.vertices = {{0, 0, 0}, {0.08f, 0, 0}, {0, 0.08f, 0}, {0, 0, 0.08f}};
    box.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
    gts::writePly(models / "carton.ply", box);
    MainWindow w;
    QVERIFY(gts::uitest::openInWindow(w, QString(GTS_SHARED_DIR) + "/data/pcl"));
    QVERIFY(w.dataset()->models().empty());
    QVERIFY(!w.instanceEdits()->startAdding(1));  // nothing to add yet
    QSignalSpy opened(&w, &MainWindow::projectOpened);
    QSignalSpy shown(&w, &MainWindow::viewShown);
    QVERIFY(w.projects()->attachModels(QString::fromStdString(models.string())));
    QVERIFY(opened.wait(60000));
    QCOMPARE(int(w.dataset()->models().size()), 1);
    QCOMPARE(QString::fromStdString(w.dataset()->models()[0].name), QString("carton"));
    QVERIFY(w.hasUnsavedChanges());  // the attachment is a change of the project's
    if (!w.currentBundle()) QVERIFY(shown.wait(60000));
    // Added where the cloud has a point, in the middle of the Kinect frame.
    const auto& depth = w.currentBundle()->view->depth;
    int u = depth.cols / 2, v = depth.rows / 2;
    while (u < depth.cols - 1 && !(depth.at<float>(v, u) > 0))
      ++u;
    QVERIFY(w.instanceEdits()->startAdding(1));
    QVERIFY(w.instanceEdits()->placeAt(u, v));
    QCOMPARE(int(w.document()->instances(0, 0).size()), 1);
    // Saved and reopened, the project brings the models back with the instance.
    const QString project = QString(GTS_TEST_TMP) + "/attach-models.gtsproj";
    QVERIFY(w.saveProject(project));
    MainWindow again;
    again.setErrorDialogsEnabled(false);
    QSignalSpy reopened(&again, &MainWindow::projectOpened);
    again.openProject(project);
    QVERIFY(reopened.wait(60000));
    QCOMPARE(int(again.dataset()->models().size()), 1);
    QCOMPARE(int(again.document()->instances(0, 0).size()), 1);
    // The export: a Willow dataset with the object and its instance.
    const fs::path out = fs::path(GTS_TEST_TMP) / "attach-models-export";
    fs::remove_all(out);
    QSignalSpy exported(&w, &MainWindow::exported);
    QSignalSpy failed(&w, &MainWindow::exportFailed);
    w.exportCorrected(QString::fromStdString(out.string()), true, false, false);
    QTRY_VERIFY_WITH_TIMEOUT(!exported.isEmpty() || !failed.isEmpty(), 120000);
    QVERIFY2(failed.isEmpty(), qPrintable(w.lastError()));
    const auto back = gts::openDataset(out / "willow");
    QCOMPARE(int(back->models().size()), 1);
    QCOMPARE(int(back->instances(0, 0).size()), 1);
    QCOMPARE(back->instances(0, 0)[0].objectId, 1);
  }
};

int main(int argc, char** argv) {
  QSurfaceFormat::setDefaultFormat(QVTKOpenGLNativeWidget::defaultFormat());
  QApplication app(argc, argv);
  InstanceEditsTest test;
  return QTest::qExec(&test, argc, argv);
}

#include "test_instance_edits.moc"
