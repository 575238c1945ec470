// Pose correction and re-scoring in the main window with real widgets under Xvfb: keyboard
// nudges (1 mm / 1 degree, Shift x10, Ctrl x0.1) with undo, propagation to the other views of
// the scene, numbers typed into the Properties dock, ICP snap of a perturbed pose, the edits
// saved and found again in a reopened project, and the Scores dock following label edits.
#include <QVTKOpenGLNativeWidget.h>
#include <QAction>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QPushButton>
#include <QRegularExpression>
#include <QSignalSpy>
#include <QStandardItemModel>
#include <QSurfaceFormat>
#include <QUndoStack>
#include <QtTest>
#include <cmath>
#include <filesystem>

#include "gts/annotate/document.h"
#include "gts/common/progress.h"
#include "gts/dataset/dataset.h"
#include "gts/dataset/hypothesis.h"
#include "gts/io/bop_results.h"
#include "gts/io/open_dataset.h"
#include "gts/synth/synthesize.h"
#include "gts/ui/cloud_view.h"
#include "gts/ui/image_view.h"
#include "gts/ui/instance_table.h"
#include "gts/ui/main_window.h"
#include "gts/ui/properties_panel.h"
#include "gts/ui/score_panel.h"
#include "gts/ui/view_bundle.h"
#include "ui_test_support.h"

namespace fs = std::filesystem;
using gts::ui::MainWindow;

namespace {
double angleDeg(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return Eigen::AngleAxisd(a.rotation().transpose() * b.rotation()).angle() * 180.0 / M_PI;
}
double distanceMm(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return (a.translation() - b.translation()).norm() * 1000.0;
}
using gts::uitest::sendMouse;

// The instance of the view the tests align: the most visible box (12 triangles; a box's pose
// is fully fixed by its shape, unlike a can's turn about its axis).
int mostVisibleBox(const gts::ui::ViewBundle& b) {
  int best = -1;
  for (std::size_t i = 0; i < b.meshes.size(); ++i)
    if (b.meshes[i] && b.meshes[i]->triangles.size() == 12 &&
        (best < 0 || b.autoFraction[i] > b.autoFraction[best]))
      best = int(i);
  return best;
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
    w.cloudView()->setFocus();  // pose keys act while a view has the focus, as after a click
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
    dataset_ = gts::uitest::syntheticDataset("small-pose", gts::SynthOptions::small());
  }

  void nudgesUndoPropagateAndTravelWithTheProject() {
    MainWindow w;
    open(w);
    w.selectInstance(0);
    const Eigen::Isometry3d start = pose(w, 0);
    const int steps = w.undoStack()->count();
    const std::size_t logged = w.document()->changeLog().size();
    // Presses a person makes within 2 s may be seconds apart under a sanitizer: a wide window.
    w.setNudgeRunInterval(600000);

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

    // The run of nudges is one undo step and one change per view in the log (each press was its
    // own step); undo takes the whole run back, redo reapplies it.
    QCOMPARE(w.undoStack()->count(), steps + 1);
    const std::size_t perRun = w.document()->changeLog().size() - logged;
    QVERIFY(perRun >= 1 && perRun <= w.dataset()->scenes()[0].views.size());
    const Eigen::Isometry3d afterRun = pose(w, 0);
    QVERIFY(press(w, Qt::Key_Z, Qt::ControlModifier));
    QVERIFY(pose(w, 0).isApprox(start, 1e-12));
    QVERIFY(press(w, Qt::Key_Z, Qt::ControlModifier | Qt::ShiftModifier));
    QVERIFY(pose(w, 0).isApprox(afterRun, 1e-12));
    // After a pause (longer than the interval) a nudge starts a new step.
    w.setNudgeRunInterval(50);
    QTest::qWait(100);
    QVERIFY(press(w, Qt::Key_D));
    QCOMPARE(w.undoStack()->count(), steps + 2);
    QVERIFY(press(w, Qt::Key_Z, Qt::ControlModifier));
    QVERIFY(pose(w, 0).isApprox(afterRun, 1e-12));
    QVERIFY(press(w, Qt::Key_Z, Qt::ControlModifier | Qt::ShiftModifier));
    QVERIFY(std::abs(angleDeg(pose(w, 0), beforeTurn) - 2.0) < 1e-6);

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

  void snapRecoversAPerturbedPose() {
    MainWindow w;
    open(w);
    const int box = mostVisibleBox(*w.currentBundle());
    QVERIFY(box >= 0);
    w.selectInstance(box);
    const Eigen::Isometry3d truth = pose(w, box);
    // 15 mm and 5 degrees off, the way a user would leave it after a rough placement.
    QSignalSpy shown(&w, &MainWindow::viewShown);
    w.nudgeSelected(Eigen::Vector3d(0.010, -0.008, 0.008),
                    Eigen::Vector3d(1, 2, 0.5).normalized() * (5.0 * M_PI / 180.0));
    QVERIFY(shown.wait(20000));
    QVERIFY(distanceMm(pose(w, box), truth) > 14.0);
    QSignalSpy snapped(&w, &MainWindow::snapped);
    shown.clear();
    QTest::keyClick(&w, Qt::Key_S);
    QVERIFY(snapped.wait(30000));
    QVERIFY(snapped.front().front().toBool());
    QVERIFY(shown.wait(20000));
    const double dt = distanceMm(pose(w, box), truth), dr = angleDeg(pose(w, box), truth);
    QVERIFY2(dt < 5.0 && dr < 2.0,
             qPrintable(QString("after snap: %1 mm, %2 deg").arg(dt).arg(dr)));
    // The residual before and after is shown, and the snap is one undoable step.
    QVERIFY(w.propertiesPanel()->alignmentText().contains("residual"));
    // A second snap of a pose in place is applied only if it fits better (it once took
    // 1.66 -> 1.67 mm); kept, the pose is exactly the first snap's.
    const Eigen::Isometry3d snappedOnce = pose(w, box);
    snapped.clear();
    QTest::keyClick(&w, Qt::Key_S);
    QVERIFY(snapped.wait(30000));
    if (snapped.front().front().toBool()) {
      QVERIFY(shown.wait(20000));
      // Applied: the fit the dock reports is no worse (lower residual, or clearly more support);
      // it shows the residuals to 0.01 mm, so a slightly lower one may read the same.
      const QRegularExpression fit(
          R"(residual ([0-9.]+) mm → ([0-9.]+) mm \(([0-9]+) → ([0-9]+) inlier)");
      const auto m = fit.match(w.propertiesPanel()->alignmentText());
      QVERIFY2(m.hasMatch(), qPrintable(w.propertiesPanel()->alignmentText()));
      QVERIFY(m.captured(2).toDouble() <= m.captured(1).toDouble() ||
              m.captured(4).toDouble() >= 1.05 * m.captured(3).toDouble());
    } else {
      QVERIFY(pose(w, box).isApprox(snappedOnce, 1e-12));
    }
    QVERIFY(distanceMm(pose(w, box), truth) < 5.0);
    shown.clear();
    QTest::keyClick(&w, Qt::Key_Z, Qt::ControlModifier);
    if (snapped.front().front().toBool()) {  // undo the second snap, then the first
      QVERIFY(shown.wait(20000));
      shown.clear();
      QTest::keyClick(&w, Qt::Key_Z, Qt::ControlModifier);
    }
    QVERIFY(shown.wait(20000));
    QVERIFY(distanceMm(pose(w, box), truth) > 14.0);
  }

  void placesFromThreePointPairs() {
    MainWindow w;
    open(w);
    const int box = mostVisibleBox(*w.currentBundle());
    w.selectInstance(box);
    const Eigen::Isometry3d truth = pose(w, box);
    QSignalSpy shown(&w, &MainWindow::viewShown);
    w.nudgeSelected(Eigen::Vector3d(0.03, 0, 0), Eigen::Vector3d(0, 0, 0.2));  // 3 cm, 11 deg off
    QVERIFY(shown.wait(20000));
    // Pairs of pixels: a model point where the wrong pose renders it, then where the true pose
    // puts the same model point - as a user clicks corners of the object's two outlines.
    const auto b = w.currentBundle();
    const gts::CameraIntrinsics& k = b->view->intrinsics;
    const Eigen::Isometry3d wrong = pose(w, box);
    std::vector<std::pair<QPoint, QPoint>> clicks;
    for (int v = 0; v < k.height && clicks.size() < 5; v += 5)
      for (int u = 0; u < k.width && clicks.size() < 5; u += 5) {
        if (b->visibility->renderedId.at<int>(v, u) != box) continue;
        const Eigen::Vector3d cam =
            k.backproject(u, v, b->visibility->renderedDepth.at<float>(v, u));
        const Eigen::Vector3d placed = truth * (wrong.inverse() * cam);
        const Eigen::Vector2d there = k.project(placed);
        const QPoint target(int(std::floor(there.x())), int(std::floor(there.y())));
        if (target.x() < 0 || target.y() < 0 || target.x() >= k.width || target.y() >= k.height)
          continue;
        // Where the user sees that model point in the image: the observed surface there is the
        // point itself (not an occluder, not the table behind an edge).
        const cv::Vec3f c = b->view->cloud.at<cv::Vec3f>(target.y(), target.x());
        bool farEnough = std::isfinite(c[2]) && std::abs(c[2] - placed.z()) < 0.004;
        for (const auto& [m, t] : clicks)
          farEnough &= (m - QPoint(u, v)).manhattanLength() > 40;
        if (farEnough) clicks.push_back({QPoint(u, v), target});
      }
    QVERIFY(clicks.size() >= 3);
    QTest::keyClick(&w, Qt::Key_P);
    QVERIFY(w.isPlacing());
    for (const auto& [m, t] : clicks) {
      QVERIFY(w.placementPick(m.x(), m.y()));
      QVERIFY(w.placementPick(t.x(), t.y()));
    }
    QCOMPARE(int(w.imageView()->markers().size()), int(clicks.size() * 2));
    shown.clear();
    QTest::keyClick(&w, Qt::Key_Return);
    QVERIFY(shown.wait(20000));
    QVERIFY(!w.isPlacing());
    // Observed points carry sensor noise and clicks a pixel's rounding: a rough placement, far
    // closer than before, which Snap then finishes.
    // Errors measured at the box's centre (its model origin lies at a corner).
    const auto mesh = b->meshes[box];
    const Eigen::Vector3d c = 0.5 * (mesh->minCorner() + mesh->maxCorner()).cast<double>();
    const auto centreMm = [&](const Eigen::Isometry3d& p) {
      return (p * c - truth * c).norm() * 1000.0;
    };
    const double before = centreMm(wrong);
    double dt = centreMm(pose(w, box)), dr = angleDeg(pose(w, box), truth);
    QVERIFY2(dt < before / 2 && dr < 6.0,
             qPrintable(QString("placed: %1 mm, %2 deg (from %3 mm)").arg(dt).arg(dr).arg(before)));
    QVERIFY(w.propertiesPanel()->alignmentText().contains("RMS"));
    QSignalSpy snapped(&w, &MainWindow::snapped);
    shown.clear();
    w.snapSelected();
    QVERIFY(snapped.wait(30000));
    QVERIFY(shown.wait(20000));
    dt = distanceMm(pose(w, box), truth);
    dr = angleDeg(pose(w, box), truth);
    QVERIFY2(dt < 5.0 && dr < 2.0,
             qPrintable(QString("placed + snapped: %1 mm, %2 deg").arg(dt).arg(dr)));
  }

  void gizmoDragPreviewsLiveAndIsOneEdit() {
    MainWindow w;
    open(w);
    const int box = mostVisibleBox(*w.currentBundle());
    w.selectInstance(box);
    gts::ui::CloudView* view = w.cloudView();
    QVERIFY(view->isPoseGizmoVisible());
    const Eigen::Isometry3d start = pose(w, box);
    const QPointF from = view->gizmoHandlePosition(gts::ui::CloudView::GizmoHandle::TranslateX);
    QVERIFY(from.x() >= 0);
    const int previews = w.livePreviewCount();
    sendMouse(view, QEvent::MouseButtonPress, from.toPoint(), Qt::LeftButton);
    for (int k = 1; k <= 10; ++k) {
      sendMouse(view, QEvent::MouseMove, (from + QPointF(4.0 * k, 0)).toPoint(), Qt::LeftButton);
      QApplication::processEvents();  // the preview is built between moves
    }
    QVERIFY(w.livePreviewCount() >= previews + 5);
    QVERIFY(w.grab().save(QString(GTS_TEST_TMP) + "/gizmo_drag_main_window.png"));
    // While dragging nothing is edited yet.
    QVERIFY(pose(w, box).isApprox(start, 1e-12));
    QSignalSpy shown(&w, &MainWindow::viewShown);
    sendMouse(view, QEvent::MouseButtonRelease, (from + QPointF(40, 0)).toPoint(), Qt::NoButton);
    QVERIFY(shown.wait(20000));
    const Eigen::Vector3d moved =
        start.rotation().transpose() * (pose(w, box).translation() - start.translation());
    QVERIFY2(moved.x() > 0.002 && std::abs(moved.y()) < 1e-9 && std::abs(moved.z()) < 1e-9,
             qPrintable(QString("moved %1 %2 %3").arg(moved.x()).arg(moved.y()).arg(moved.z())));
    QVERIFY(view->isPoseGizmoVisible());  // still on the instance, at its new pose
    QVERIFY(view->poseGizmoPose().isApprox(pose(w, box), 1e-9));
    shown.clear();
    QTest::keyClick(&w, Qt::Key_Z, Qt::ControlModifier);
    QVERIFY(shown.wait(20000));
    QVERIFY(pose(w, box).isApprox(start, 1e-12));
  }

  void exportsTheCorrectedLabelSets() {
    MainWindow w;
    open(w);
    // Two corrections: instance 0 labelled fully occluded by hand, instance 1 moved 2 cm.
    w.selectInstance(0);
    QVERIFY(press(w, Qt::Key_3));
    w.selectInstance(1);
    QSignalSpy shown(&w, &MainWindow::viewShown);
    w.nudgeSelected(Eigen::Vector3d(0.02, 0, 0), Eigen::Vector3d::Zero());
    QVERIFY(shown.wait(20000));
    const auto keys = w.document()->keys(0, 0);
    const Eigen::Isometry3d moved = pose(w, 1);

    const fs::path out = fs::path(GTS_TEST_TMP) / "exported_corrected";
    fs::remove_all(out);
    QSignalSpy exported(&w, &MainWindow::exported);
    w.exportCorrected(QString::fromStdString(out.string()), true, true, false);
    QVERIFY(exported.wait(120000));
    for (const char* part :
         {"willow", "willow-vis", "willow-20", "bop", "changes.md", "changes.csv"})
      QVERIFY2(fs::exists(out / part), part);
    // willow/ and bop/ hold every corrected instance; the manual label and the pose are there.
    for (const char* part : {"willow", "bop"}) {
      const auto d = gts::openDataset(out / part);
      const auto inst = d->instances(0, 0);
      QCOMPARE(inst.size(), keys.size());
      QVERIFY(inst[0].label == gts::VisibilityLabel::FullyOccluded);
      QVERIFY(inst[1].pose.isApprox(moved, 1e-6));
    }
    // willow-vis/ has no fully occluded instance: instance 0 is gone from its view.
    const auto vis = gts::openDataset(out / "willow-vis");
    for (const auto& g : vis->instances(0, 0))
      QVERIFY(!(g.objectId == keys[0].objectId && g.instanceIndex == keys[0].instanceIndex));
    const auto twenty = gts::openDataset(out / "willow-20");
    for (std::size_t s = 0; s < twenty->scenes().size(); ++s)
      for (std::size_t v = 0; v < twenty->scenes()[s].views.size(); ++v)
        for (const auto& g : twenty->instances(s, v))
          QVERIFY(g.visibleFraction && *g.visibleFraction >= 0.2);
    // The change summary names the manual change; the source is untouched.
    QFile md(QString::fromStdString((out / "changes.md").string()));
    QVERIFY(md.open(QIODevice::ReadOnly));
    QVERIFY(QString::fromUtf8(md.readAll()).contains("fully_occluded"));
    QVERIFY(
        w.dataset()->instances(0, 0)[1].pose.isApprox(w.document()->sourceInstance(keys[1])->pose));
    // Again into the same folder: refused without force.
    QSignalSpy failed(&w, &MainWindow::exportFailed);
    w.exportCorrected(QString::fromStdString(out.string()), true, true, false);
    QVERIFY(failed.wait(20000));
  }

  void autoLabelsTheWholeDatasetInOneStep() {
    MainWindow w;
    open(w);
    w.selectInstance(0);
    QVERIFY(press(w, Qt::Key_4));  // a manual label, which the automatic run must keep
    const std::size_t before = w.undoStack()->count();
    QSignalSpy done(&w, &MainWindow::datasetAutoLabelled);
    QTest::keyClick(&w, Qt::Key_L, Qt::ControlModifier | Qt::ShiftModifier);
    QVERIFY(done.wait(60000));
    const int changed = done.front().front().toInt();
    QVERIFY(changed >= 0);
    QCOMPARE(std::size_t(w.undoStack()->count()), before + 1);  // one undo step
    const gts::AnnotationDocument& doc = *w.document();
    QVERIFY(doc.instances(0, 0)[0].label == gts::VisibilityLabel::Ignore);
    QVERIFY(doc.instances(0, 0)[0].provenance == gts::Provenance::Manual);
    // Every other instance of every view now has an automatic label with its fraction, and the
    // labels agree with the generator's exact ones nearly everywhere.
    int total = 0, agree = 0;
    const gts::Dataset& d = *w.dataset();
    for (std::size_t s = 0; s < d.scenes().size(); ++s)
      for (std::size_t v = 0; v < d.scenes()[s].views.size(); ++v) {
        const auto source = d.instances(s, v);
        const auto now = doc.instances(s, v);
        for (std::size_t i = 0; i < now.size(); ++i) {
          if (s == 0 && v == 0 && i == 0) continue;
          ++total;
          QVERIFY(now[i].provenance == gts::Provenance::Auto || now[i].label == source[i].label);
          QVERIFY(now[i].visibleFraction.has_value());
          if (now[i].label == source[i].label) ++agree;
        }
      }
    QVERIFY2(agree >= total * 9 / 10, qPrintable(QString("%1 of %2").arg(agree).arg(total)));
    // "Labels changed" counts the labels that differ now, not the ones merely marked automatic
    // (it counted every instance the run touched).
    QCOMPARE(changed, total - agree);
    // Undo takes the whole run back in one step.
    QSignalSpy shown(&w, &MainWindow::viewShown);
    QTest::keyClick(&w, Qt::Key_Z, Qt::ControlModifier);
    QVERIFY(shown.wait(20000));
    QVERIFY(doc.instances(0, 1)[0].provenance == gts::Provenance::Source);
  }

  void labelComboAndSensitivityInTheInstancesDock() {
    MainWindow w;
    open(w);
    gts::ui::InstanceTable* table = w.instanceTable();
    const QModelIndex cell = table->model()->index(1, gts::ui::InstanceTableModel::Label);
    table->setFocus();
    table->setCurrentIndex(cell);
    QTest::keyClick(table, Qt::Key_F2);  // F2 edits, as double-click does
    auto* combo = table->findChild<QComboBox*>("labelEditor");
    QVERIFY(combo != nullptr);
    QCOMPARE(combo->count(), 5);  // the four labels of keys 1-4, and "unknown" (not choosable)
    QVERIFY(!qobject_cast<QStandardItemModel*>(combo->model())->item(4)->isEnabled());
    QSignalSpy shown(&w, &MainWindow::viewShown);
    combo->setCurrentIndex(2);
    Q_EMIT combo->activated(2);  // the user picks "fully occluded"
    QVERIFY(shown.wait(20000));
    QVERIFY(w.document()->instances(0, 0)[1].label == gts::VisibilityLabel::FullyOccluded);
    QVERIFY(w.document()->instances(0, 0)[1].provenance == gts::Provenance::Manual);
    QCOMPARE(w.selectedInstance(), 1);
    // The computed fraction and its spread over the sensitivity deltas, with the deltas listed.
    const QModelIndex spread = table->model()->index(1, gts::ui::InstanceTableModel::Sensitivity);
    QVERIFY(spread.data().toString().startsWith("±"));
    QVERIFY(spread.data(Qt::ToolTipRole).toString().contains("25 mm"));
    QVERIFY(w.propertiesPanel()->sensitivityText().contains("5 mm"));
  }

  void noEditWithoutTheUsersChoice() {
    // Focus moving through the app must never edit: arrows in the Instances table move the
    // selection, not the object; a label editor closed without a choice and a pose field left
    // untouched change nothing.
    MainWindow w;
    open(w);
    w.selectInstance(0);
    const std::size_t steps = std::size_t(w.undoStack()->count());
    gts::ui::InstanceTable* table = w.instanceTable();
    table->setFocus();
    QTest::keyClick(table, Qt::Key_Down);
    QTest::keyClick(table, Qt::Key_Up);
    QTest::qWait(200);
    QCOMPARE(std::size_t(w.undoStack()->count()), steps);
    // The label editor opened and closed by moving the focus away.
    const QModelIndex cell = table->model()->index(1, gts::ui::InstanceTableModel::Label);
    table->setCurrentIndex(cell);
    QTest::keyClick(table, Qt::Key_F2);
    QVERIFY(table->findChild<QComboBox*>("labelEditor") != nullptr);
    w.propertiesPanel()->poseField(0)->setFocus();  // leaves the editor ...
    w.propertiesPanel()->poseField(1)->setFocus();  // ... and an untouched pose field
    w.cloudView()->setFocus();
    QTest::qWait(200);
    QCOMPARE(std::size_t(w.undoStack()->count()), steps);
    QVERIFY(!w.document()->isEdited(w.document()->keys(0, 0)[1]));
  }

  void placementClicksDoNotSelectAndEndWithTheView() {
    MainWindow w;
    open(w);
    const int box = mostVisibleBox(*w.currentBundle());
    w.selectInstance(box);
    QTest::keyClick(&w, Qt::Key_P);
    QVERIFY(w.isPlacing());
    // A click on another instance's pixels is a pick, not a selection.
    const auto b = w.currentBundle();
    QPoint other(-1, -1);
    for (int v = 0; v < b->view->intrinsics.height && other.x() < 0; v += 4)
      for (int u = 0; u < b->view->intrinsics.width && other.x() < 0; u += 4) {
        const int id = b->visibility->renderedId.at<int>(v, u);
        if (id >= 0 && id != box) other = QPoint(u, v);
      }
    QVERIFY(other.x() >= 0);
    gts::ui::ImageView* image = w.imageView();
    const QPoint at = image->pixelCentre(other.x(), other.y()).toPoint();
    QTest::mouseClick(image, Qt::LeftButton, Qt::NoModifier, at);
    QCOMPARE(w.selectedInstance(), box);
    QVERIFY(w.isPlacing());
    // Another view ends the placement: its points belong to the first view.
    QSignalSpy shown(&w, &MainWindow::viewShown);
    QTest::keyClick(&w, Qt::Key_PageDown);
    QVERIFY(shown.wait(20000));
    QVERIFY(!w.isPlacing());
    QVERIFY(image->markers().empty());
  }

  void aDatasetOpenedAfterAProjectIsUntitled() {
    const QString project = QString(GTS_TEST_TMP) + "/before_plain.gtsproj";
    MainWindow w;
    open(w);
    QVERIFY(w.saveProject(project));
    QCOMPARE(w.projectFile(), project);
    QSignalSpy shown(&w, &MainWindow::viewShown);
    w.openDataset(dataset_);
    QVERIFY(shown.wait(30000));
    // Saving or autosaving now must not write this work over the project.
    QVERIFY(w.projectFile().isEmpty());
    QVERIFY(!w.autosaveFile().startsWith(project));
  }

  void smallTurnsReadAsSmallAngles() {
    // A small negative tilt reads as one, not as (179, 180, -180); typed back, it is the same.
    gts::ui::PropertiesPanel panel;
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.linear() = (Eigen::AngleAxisd(-0.5 * M_PI / 180, Eigen::Vector3d::UnitX()) *
                     Eigen::AngleAxisd(0.25 * M_PI / 180, Eigen::Vector3d::UnitY()))
                        .toRotationMatrix();
    panel.showPose(pose);
    QCOMPARE(panel.poseField(3)->value(), -0.5);
    QCOMPARE(panel.poseField(4)->value(), 0.25);
    QCOMPARE(panel.poseField(5)->value(), 0.0);
    QVERIFY(panel.enteredPose(3).rotation().isApprox(pose.rotation(), 1e-9));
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
