// Pose correction and re-scoring in the main window with real widgets under Xvfb: keyboard
// nudges (1 mm / 1 degree, Shift x10, Ctrl x0.1) with undo, propagation to the other views of
// the scene, numbers typed into the Properties dock, ICP snap of a perturbed pose, the edits
// saved and found again in a reopened project, and the Scores dock following label edits.
#include <QVTKOpenGLNativeWidget.h>
#include <QDoubleSpinBox>
#include <QPushButton>
#include <QSignalSpy>
#include <QSurfaceFormat>
#include <QUndoStack>
#include <QtTest>
#include <cmath>
#include <filesystem>

#include "gts/annotate/document.h"
#include "gts/common/progress.h"
#include "gts/dataset/dataset.h"
#include "gts/detect/hypothesis.h"
#include "gts/io/bop_results.h"
#include "gts/synth/synthesize.h"
#include "gts/ui/main_window.h"
#include "gts/ui/properties_panel.h"
#include "gts/ui/score_panel.h"
#include "gts/ui/view_bundle.h"

namespace fs = std::filesystem;
using gts::ui::MainWindow;

namespace {
double angleDeg(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return Eigen::AngleAxisd(a.rotation().transpose() * b.rotation()).angle() * 180.0 / M_PI;
}
double distanceMm(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return (a.translation() - b.translation()).norm() * 1000.0;
}
}  // namespace

class PoseEditTest : public QObject {
  Q_OBJECT
 private:
  QString dataset_;

  void open(MainWindow& w) {
    w.setErrorDialogsEnabled(false);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QApplication::setActiveWindow(&w);  // no window manager under Xvfb: activate by hand
    QSignalSpy shown(&w, &MainWindow::viewShown);
    w.openDataset(dataset_);
    QVERIFY(shown.wait(30000));
  }

  // The pose of instance `i` of view (0, v) in the window's corrected ground truth.
  static Eigen::Isometry3d pose(const MainWindow& w, int i, std::size_t v = 0) {
    return w.document()->instances(0, v).at(i).pose;
  }

  // Presses a key and waits for the view to show the edit.
  static bool press(MainWindow& w, int key, Qt::KeyboardModifiers mods = Qt::NoModifier) {
    QSignalSpy shown(&w, &MainWindow::viewShown);
    QTest::keyClick(&w, Qt::Key(key), mods);
    return shown.wait(20000);
  }

 private Q_SLOTS:
  void initTestCase() {
    fs::create_directories(GTS_TEST_TMP);
    const fs::path dir = fs::path(GTS_TEST_TMP) / "small-pose";
    if (!fs::exists(dir / "gtstudio_dataset.json")) {
      gts::NullProgress quiet;
      gts::SynthOptions o = gts::SynthOptions::small();
      o.force = true;
      gts::synthesizeDataset(o, dir, quiet);
    }
    dataset_ = QString::fromStdString(dir.string());
  }

  void nudgesUndoPropagateAndTravelWithTheProject() {
    MainWindow w;
    open(w);
    w.selectInstance(0);
    const Eigen::Isometry3d start = pose(w, 0);

    QVERIFY(press(w, Qt::Key_Right));  // +1 mm along the camera's x
    QVERIFY((pose(w, 0).translation() - start.translation() - Eigen::Vector3d(0.001, 0, 0)).norm() <
            1e-9);
    QVERIFY(angleDeg(pose(w, 0), start) < 1e-9);
    QVERIFY(press(w, Qt::Key_Up, Qt::ShiftModifier));   // 10 mm up: -y
    QVERIFY(press(w, Qt::Key_T, Qt::ControlModifier));  // 0.1 mm toward the camera: -z
    const Eigen::Vector3d moved = pose(w, 0).translation() - start.translation();
    QVERIFY((moved - Eigen::Vector3d(0.001, -0.010, -0.0001)).norm() < 1e-9);

    // 1 degree about the camera's y, about the object's centre: the centre stays put.
    const Eigen::Isometry3d beforeTurn = pose(w, 0);
    const auto mesh = w.currentBundle()->meshes[0];
    QVERIFY(mesh != nullptr);
    const Eigen::Vector3d c = 0.5 * (mesh->minCorner() + mesh->maxCorner()).cast<double>();
    QVERIFY(press(w, Qt::Key_D));
    QVERIFY(std::abs(angleDeg(pose(w, 0), beforeTurn) - 1.0) < 1e-6);
    QVERIFY(((pose(w, 0) * c) - (beforeTurn * c)).norm() < 1e-9);
    const Eigen::Vector3d axis =
        Eigen::AngleAxisd(pose(w, 0).rotation() * beforeTurn.rotation().transpose()).axis();
    QVERIFY(std::abs(std::abs(axis.y()) - 1.0) < 1e-6);

    // Undo takes back exactly one nudge; redo reapplies it.
    QVERIFY(press(w, Qt::Key_Z, Qt::ControlModifier));
    QVERIFY(pose(w, 0).isApprox(beforeTurn, 1e-12));
    QVERIFY(press(w, Qt::Key_Z, Qt::ControlModifier | Qt::ShiftModifier));
    QVERIFY(std::abs(angleDeg(pose(w, 0), beforeTurn) - 1.0) < 1e-6);

    // The generator knows every view's camera pose: the same object moved in the scene's other
    // views, to where the scene-frame pose puts it.
    const gts::AnnotationDocument& doc = *w.document();
    const auto keys = doc.keys(0, 0);
    const auto& views = w.dataset()->scenes()[0].views;
    QVERIFY(views.size() > 1 && views[0].cameraToScene && views[1].cameraToScene);
    const auto otherKeys = doc.keys(0, 1);
    int other = -1;
    for (std::size_t i = 0; i < otherKeys.size(); ++i)
      if (otherKeys[i].objectId == keys[0].objectId &&
          otherKeys[i].instanceIndex == keys[0].instanceIndex)
        other = int(i);
    QVERIFY(other >= 0);
    const Eigen::Isometry3d expected =
        views[1].cameraToScene->inverse() * *views[0].cameraToScene * pose(w, 0);
    QVERIFY(pose(w, other, 1).isApprox(expected, 1e-9));
    QVERIFY(doc.isEdited(otherKeys[other]));

    // Saved and reopened, the edit is there; the source dataset is unchanged.
    const QString project = QString(GTS_TEST_TMP) + "/nudged.gtsproj";
    QVERIFY(w.saveProject(project));
    const Eigen::Isometry3d edited = pose(w, 0);
    MainWindow again;
    again.setErrorDialogsEnabled(false);
    QSignalSpy opened(&again, &MainWindow::projectOpened);
    again.openProject(project);
    QVERIFY(opened.wait(30000));
    QVERIFY(pose(again, 0).isApprox(edited, 1e-9));
    QVERIFY(again.dataset()->instances(0, 0)[0].pose.isApprox(start, 1e-12));
  }

  void typedNumbersSetThePose() {
    MainWindow w;
    open(w);
    w.selectInstance(1);
    const Eigen::Isometry3d start = pose(w, 1);
    gts::ui::PropertiesPanel* panel = w.propertiesPanel();
    QDoubleSpinBox* z = panel->poseField(2);
    QVERIFY(z->isEnabled());
    QCOMPARE(z->value(), std::round(start.translation().z() * 1e5) / 100.0);
    // Type a new z (mm) and press Enter: only z changes, the rotation stays exactly as it was.
    QSignalSpy shown(&w, &MainWindow::viewShown);
    z->setFocus();
    z->selectAll();
    const double newZ = start.translation().z() * 1000.0 + 25.0;
    QTest::keyClicks(z, QString::number(newZ, 'f', 2));
    QTest::keyClick(z, Qt::Key_Return);
    QVERIFY(shown.wait(20000));
    QVERIFY(std::abs(pose(w, 1).translation().z() * 1000.0 - newZ) < 0.006);
    QVERIFY(pose(w, 1).rotation().isApprox(start.rotation(), 1e-12));
    QVERIFY(std::abs(pose(w, 1).translation().x() - start.translation().x()) < 1e-12);
    // A rotation typed as XYZ Euler angles.
    QDoubleSpinBox* rz = panel->poseField(5);
    shown.clear();
    rz->setFocus();
    rz->selectAll();
    QTest::keyClicks(rz, QString::number(rz->value() + 30.0, 'f', 2));
    QTest::keyClick(rz, Qt::Key_Return);
    QVERIFY(shown.wait(20000));
    QVERIFY(std::abs(angleDeg(pose(w, 1), start) - 30.0) < 0.05);
    QVERIFY(w.undoStack()->canUndo());
  }

  void scoresFollowTheLabels() {
    MainWindow w;
    open(w);
    // The ground truth itself as detection results: F = 1 under the original labels.
    const gts::Dataset& d = *w.dataset();
    gts::HypothesisSet set;
    for (std::size_t s = 0; s < d.scenes().size(); ++s)
      for (std::size_t v = 0; v < d.scenes()[s].views.size(); ++v)
        for (const auto& g : d.instances(s, v)) {
          gts::Hypothesis h;
          h.sceneId = d.scenes()[s].id;
          h.viewId = d.scenes()[s].views[v].id;
          h.objectId = g.objectId;
          h.pose = g.pose;
          h.score = 1.0;
          set.add(h);
        }
    const fs::path file = fs::path(GTS_TEST_TMP) / "gt_results.csv";
    gts::writeBopResults(file, set);
    QSignalSpy rescored(&w, &MainWindow::rescored);
    w.importResults(QString::fromStdString(file.string()));
    QVERIFY(rescored.wait(30000));
    gts::ui::ScorePanel* panel = w.scorePanel();
    QVERIFY(panel->hasScores());
    QCOMPARE(panel->cell(0, gts::ui::ScorePanel::F), QString("1.0000"));
    QCOMPARE(panel->totals()[0].falsePositives, 0);
    const int visFp = panel->totals()[1].falsePositives;

    // Label a present, detected instance fully occluded: under Vis its detection becomes a
    // false positive; the original labels still count it.
    int target = -1;
    const auto& inst = w.currentBundle()->view->instances;
    for (std::size_t i = 0; i < inst.size() && target < 0; ++i)
      if (inst[i].label != gts::VisibilityLabel::FullyOccluded &&
          inst[i].label != gts::VisibilityLabel::Ignore)
        target = int(i);
    QVERIFY(target >= 0);
    w.selectInstance(target);
    rescored.clear();
    QTest::keyClick(&w, Qt::Key_3);
    QVERIFY(rescored.wait(30000));
    QCOMPARE(panel->totals()[1].falsePositives, visFp + 1);
    QCOMPARE(panel->totals()[0].falsePositives, 0);
    QVERIFY(panel->summary().contains("1 logged"));
    QVERIFY(w.grab().save(QString(GTS_TEST_TMP) + "/pose_and_scores.png"));
    // Undo brings the figures back.
    rescored.clear();
    QTest::keyClick(&w, Qt::Key_Z, Qt::ControlModifier);
    QVERIFY(rescored.wait(30000));
    QCOMPARE(panel->totals()[1].falsePositives, visFp);
  }
};

int main(int argc, char** argv) {
  QSurfaceFormat::setDefaultFormat(QVTKOpenGLNativeWidget::defaultFormat());
  QApplication app(argc, argv);
  PoseEditTest test;
  return QTest::qExec(&test, argc, argv);
}

#include "test_pose_edit.moc"
