// The main window with real widgets under Xvfb: opening a generated dataset through the same code
// path as File -> Open, walking every view with the keyboard, synchronised selection between the
// Instances dock and both views, layer toggles, docks, screenshots with asserted content, the
// error path, and imported hypotheses coloured as true/false positives and misses.
#include <QVTKOpenGLNativeWidget.h>
#include <QAction>
#include <QDockWidget>
#include <QLineEdit>
#include <QScreen>
#include <QSignalSpy>
#include <QStatusBar>
#include <QSurfaceFormat>
#include <QTableView>
#include <QTableWidget>
#include <QTreeWidget>
#include <QUndoStack>
#include <QtTest>
#include <filesystem>
#include <fstream>
#include <map>
#include <opencv2/imgproc.hpp>
#include <set>

#include "gts/common/progress.h"
#include "gts/dataset/compare.h"
#include "gts/dataset/dataset.h"
#include "gts/dataset/hypothesis.h"
#include "gts/io/bop_results.h"
#include "gts/io/open_dataset.h"
#include "gts/synth/synthesize.h"
#include "gts/ui/cloud_view.h"
#include "gts/ui/detection_breakdown.h"
#include "gts/ui/hypothesis_table.h"
#include "gts/ui/image_view.h"
#include "gts/ui/instance_table.h"
#include "gts/ui/main_window.h"
#include "gts/ui/measure_controller.h"
#include "gts/ui/score_panel.h"
#include "gts/ui/shortcuts_dialog.h"
#include "gts/ui/split_layout.h"
#include "gts/ui/view_bundle.h"
#include "ui_test_support.h"

namespace fs = std::filesystem;
using gts::ui::MainWindow;

namespace {
int distinctColours(const QImage& img) {
  QSet<QRgb> colours;
  for (int y = 0; y < img.height(); y += 5)
    for (int x = 0; x < img.width(); x += 5)
      colours.insert(img.pixel(x, y));
  return colours.size();
}

int differingPixels(const QImage& a, const QImage& b) {
  if (a.size() != b.size()) return a.width() * a.height();
  int n = 0;
  for (int y = 0; y < a.height(); ++y)
    for (int x = 0; x < a.width(); ++x)
      if (a.pixel(x, y) != b.pixel(x, y)) ++n;
  return n;
}

QString out(const QString& name) {
  return QString(GTS_TEST_TMP) + "/" + name;
}
}  // namespace

class MainWindowTest : public QObject {
  Q_OBJECT
 private:
  QString dataset_;

  // Opens the test dataset in `w` and waits for its first view.
  void open(MainWindow& w) {
    QSignalSpy shown(&w, &MainWindow::viewShown);
    w.openDataset(dataset_);
    QVERIFY(shown.wait(30000));
    QVERIFY(w.currentBundle() != nullptr);
  }

 private Q_SLOTS:
  void initTestCase() {
    dataset_ = gts::uitest::syntheticDataset("small", gts::SynthOptions::small());
  }

  void opensWalksSelectsAndToggles() {
    MainWindow w;
    w.setErrorDialogsEnabled(false);
    w.show();
    QApplication::setActiveWindow(&w);
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QApplication::setActiveWindow(&w);  // no window manager under Xvfb: activate by hand
    QSignalSpy opened(&w, &MainWindow::datasetOpened);
    open(w);
    QCOMPARE(opened.count(), 1);
    QCOMPARE(w.browser()->topLevelItemCount(), 3);
    QVERIFY(w.cloudView()->pointCount() > 10000);

    // Every view with Page Down; the counts in the browser match the bundles shown.
    QSignalSpy shown(&w, &MainWindow::viewShown);
    const int views = int(w.dataset()->viewCount());
    std::set<std::pair<int, int>> seen{{0, 0}};
    for (int i = 1; i < views; ++i) {
      shown.clear();
      QTest::keyClick(&w, Qt::Key_PageDown);
      QVERIFY2(shown.wait(30000), qPrintable(QString("view %1 did not show").arg(i)));
      const auto b = w.currentBundle();
      seen.insert({b->sceneIndex, b->viewIndex});
      const QTreeWidgetItem* item = w.browser()->topLevelItem(b->sceneIndex)->child(b->viewIndex);
      QCOMPARE(item->text(2).toInt(), int(b->view->instances.size()));
    }
    QCOMPARE(int(seen.size()), views);
    shown.clear();
    QTest::keyClick(&w, Qt::Key_PageDown);  // wraps around to the first view
    QVERIFY(shown.wait(30000));
    QCOMPARE(w.currentBundle()->sceneIndex, 0);
    QCOMPARE(w.currentBundle()->viewIndex, 0);
    shown.clear();
    QTest::keyClick(&w, Qt::Key_PageDown, Qt::ControlModifier);  // next scene
    QVERIFY(shown.wait(30000));
    QCOMPARE(w.currentBundle()->sceneIndex, 1);

    // Select the instance with the largest visible area by clicking its row in the Instances
    // dock; both views follow.
    const auto bundle = w.currentBundle();
    QVERIFY(bundle->visibility != nullptr);
    int best = -1, bestPixels = 0;
    for (std::size_t i = 0; i < bundle->visibility->instances.size(); ++i) {
      const int px = bundle->visibility->instances[i].pxVisible;
      if (px > bestPixels) best = int(i), bestPixels = px;
    }
    QVERIFY(best >= 0);
    const QImage before3d = w.cloudView()->grabFramebuffer();
    const QImage before2d = w.imageView()->grab().toImage();
    QTableView* table = w.instanceTable();
    int row = -1;
    for (int r = 0; r < table->model()->rowCount(); ++r)
      if (table->model()->index(r, 0).data(Qt::UserRole).toInt() == best) row = r;
    QVERIFY(row >= 0);
    const QRect cell = table->visualRect(table->model()->index(row, 1));
    QTest::mouseClick(table->viewport(), Qt::LeftButton, {}, cell.center());
    QCOMPARE(w.selectedInstance(), best);
    QCOMPARE(w.cloudView()->selectedInstance(), best);
    QCOMPARE(w.imageView()->selectedInstance(), best);

    // Screenshots: the selected mesh is highlighted in 3D, the 2D overlay changes, the cloud is
    // not blank, and the 2D view shows the selected instance's overlay where it projects.
    w.cloudView()->renderNow();
    const QImage after3d = w.cloudView()->grabFramebuffer();
    const QImage after2d = w.imageView()->grab().toImage();
    after3d.save(out("main_window_3d_selected.png"));
    after2d.save(out("main_window_2d_selected.png"));
    w.grab().save(out("main_window.png"));
    QVERIFY2(distinctColours(after3d) > 200, "the 3D view looks blank");
    QVERIFY2(differingPixels(before3d, after3d) > 50, "selection did not highlight in 3D");
    QVERIFY2(differingPixels(before2d, after2d) > 50, "selection did not change the 2D overlay");
    const QImage plain = w.imageView()->renderToImage(QSize(640, 480));
    const cv::Mat& mask = bundle->visibility->instances[best].maskVisib;
    const cv::Moments m = cv::moments(mask, true);
    const QPoint centre(int(m.m10 / m.m00), int(m.m01 / m.m00));
    const cv::Vec3b raw = bundle->view->color.at<cv::Vec3b>(centre.y(), centre.x());
    QVERIFY2(plain.pixel(centre) != qRgb(raw[2], raw[1], raw[0]),
             "no overlay where the selected instance projects");

    // Layer toggles reach the views.
    w.action("actionLayerMeshes")->trigger();
    QVERIFY(!w.cloudView()->isLayerVisible(gts::ui::SceneLayer::GroundTruth));
    w.cloudView()->renderNow();
    QVERIFY(differingPixels(after3d, w.cloudView()->grabFramebuffer()) > 50);
    w.action("actionLayerMeshes")->trigger();
    QVERIFY(w.cloudView()->isLayerVisible(gts::ui::SceneLayer::GroundTruth));
    w.action("actionLayerContours")->trigger();
    QVERIFY(!w.imageView()->layerVisible(gts::ui::ImageLayer::Contours));
    w.action("actionLayerResidual")->trigger();
    QVERIFY(w.imageView()->layerVisible(gts::ui::ImageLayer::Residual));

    // Docks resize and the views can become tabs and back.
    QDockWidget* dock = w.findChild<QDockWidget*>("InstancesDock");
    QVERIFY(dock);
    const int widthBefore = dock->width();
    w.resizeDocks({dock}, {widthBefore + 120}, Qt::Horizontal);
    QTRY_VERIFY(dock->width() > widthBefore);
    w.setTabbedViews(true);
    QVERIFY(w.imageView()->isVisibleTo(&w) || w.cloudView()->isVisibleTo(&w));
    w.setTabbedViews(false);
    QVERIFY(w.imageView()->isVisibleTo(&w) && w.cloudView()->isVisibleTo(&w));
  }

  void labelEditsUndoRedoAndTravelWithTheProject() {
    MainWindow w;
    w.setErrorDialogsEnabled(false);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QApplication::setActiveWindow(&w);
    open(w);
    w.selectInstance(0);
    const auto before = w.currentBundle()->view->instances[0];
    const gts::VisibilityLabel target = before.label == gts::VisibilityLabel::Ignore
                                            ? gts::VisibilityLabel::Visible
                                            : gts::VisibilityLabel::Ignore;
    QSignalSpy shown(&w, &MainWindow::viewShown);
    QTest::keyClick(&w, target == gts::VisibilityLabel::Ignore ? Qt::Key_4 : Qt::Key_1);
    QVERIFY(shown.wait(20000));
    QVERIFY(w.currentBundle()->view->instances[0].label == target);
    QVERIFY(w.currentBundle()->view->instances[0].provenance == gts::Provenance::Manual);
    QVERIFY(w.currentBundle()->edited[0]);
    QCOMPARE(
        w.instanceTable()->model()->index(0, gts::ui::InstanceTableModel::Edited).data().toString(),
        QString("edited"));
    QVERIFY(w.undoStack()->canUndo());
    // The title says there are unsaved changes (Qt's "*" where the title has "[*]").
    QVERIFY(w.windowTitle().endsWith("[*]"));
    QVERIFY(w.isWindowModified());

    shown.clear();
    QTest::keyClick(&w, Qt::Key_Z, Qt::ControlModifier);  // undo
    QVERIFY(shown.wait(20000));
    QVERIFY(w.currentBundle()->view->instances[0].label == before.label);
    QVERIFY(!w.currentBundle()->edited[0]);
    QVERIFY(!w.isWindowModified());  // undone back to what was opened
    shown.clear();
    QTest::keyClick(&w, Qt::Key_Z, Qt::ControlModifier | Qt::ShiftModifier);  // redo
    QVERIFY(shown.wait(20000));
    QVERIFY(w.currentBundle()->view->instances[0].label == target);

    // Saved with the project, the edit comes back in a new window; the source is untouched.
    const QString project = QString(GTS_TEST_TMP) + "/edits.gtsproj";
    QVERIFY(w.isWindowModified());
    QVERIFY(w.saveProject(project));
    QVERIFY(w.undoStack()->isClean());
    QVERIFY(!w.isWindowModified());
    QVERIFY(w.windowTitle().endsWith("[*]"));  // the marker's place stays for the next edit
    MainWindow again;
    again.setErrorDialogsEnabled(false);
    again.show();
    QSignalSpy opened(&again, &MainWindow::projectOpened);
    again.openProject(project);
    QVERIFY(opened.wait(30000));
    QTRY_VERIFY_WITH_TIMEOUT(again.currentBundle() != nullptr, 30000);
    QVERIFY(again.currentBundle()->view->instances[0].label == target);
    QVERIFY(again.currentBundle()->edited[0]);
    QVERIFY(again.dataset()->instances(0, 0)[0].label == before.label);
  }

  void autoLabelsAndReviewWalk() {
    MainWindow w;
    w.setErrorDialogsEnabled(false);
    w.show();
    open(w);
    const auto b = w.currentBundle();
    QCOMPARE(b->autoLabel.size(), b->view->instances.size());
    QSignalSpy shown(&w, &MainWindow::viewShown);
    w.applyAutoLabels();
    QVERIFY(shown.wait(20000));
    const auto after = w.currentBundle();
    int changed = 0;
    for (std::size_t i = 0; i < after->view->instances.size(); ++i) {
      if (b->autoLabel[i] == gts::VisibilityLabel::Unknown) continue;
      QVERIFY(after->view->instances[i].label == b->autoLabel[i]);
      if (b->view->instances[i].label != b->autoLabel[i] ||
          b->view->instances[i].provenance != gts::Provenance::Auto)
        ++changed;
      QVERIFY(after->view->instances[i].provenance == gts::Provenance::Auto);
    }
    QVERIFY(changed > 0);
    QVERIFY(w.undoStack()->canUndo());
    shown.clear();
    w.undoStack()->undo();
    QVERIFY(shown.wait(20000));
    for (std::size_t i = 0; i < b->view->instances.size(); ++i)
      QVERIFY(w.currentBundle()->view->instances[i].label == b->view->instances[i].label);

    // The review walk lands on an instance flagged for review, in this view or a later one,
    // showing no view on the way (it stepped through them all, flashing each).
    // From the last instance of the view: the next flagged one is in another view.
    const int last = int(w.currentBundle()->view->instances.size()) - 1;
    w.selectInstance(last);
    shown.clear();
    const int fromScene = w.currentBundle()->sceneIndex, fromView = w.currentBundle()->viewIndex;
    w.selectNextNeedingReview();
    auto moved = [&] {
      const auto b = w.currentBundle();
      return w.selectedInstance() >= 0 && (b->sceneIndex != fromScene || b->viewIndex != fromView ||
                                           w.selectedInstance() != last);
    };
    QTRY_VERIFY_WITH_TIMEOUT(moved(), 60000);
    if (w.currentBundle()->sceneIndex != fromScene || w.currentBundle()->viewIndex != fromView)
      QCOMPARE(shown.count(), 1);
    else
      QCOMPARE(shown.count(), 0);
    QVERIFY(w.currentBundle()->needsReview[w.selectedInstance()]);
    // The Dataset dock's Review column counts that view's flagged instances now that it was
    // shown (it counted only the labels still unknown, none on a generated dataset).
    const auto shownBundle = w.currentBundle();
    int flagged = 0;
    for (std::size_t i = 0; i < shownBundle->needsReview.size(); ++i)
      flagged += shownBundle->needsReview[i] ||
                 shownBundle->view->instances[i].label == gts::VisibilityLabel::Unknown;
    QVERIFY(flagged >= 1);
    QTreeWidgetItem* item =
        w.browser()->topLevelItem(shownBundle->sceneIndex)->child(shownBundle->viewIndex);
    QCOMPARE(item->text(3), QString::number(flagged));
  }

  void aManualLabelTheMeasurementContradictsIsFlaggedInTheTreeAndTheTable() {
    MainWindow w;
    w.setErrorDialogsEnabled(false);
    w.show();
    open(w);
    // A clearly visible instance labelled "fully occluded" by hand: two answers for one object.
    const auto bundle = w.currentBundle();
    int visible = -1;
    for (std::size_t i = 0; i < bundle->autoFraction.size(); ++i)
      if (bundle->autoFraction[i] > 0.9 && !bundle->contradicted[i]) {
        visible = int(i);
        break;
      }
    QVERIFY(visible >= 0);
    QTreeWidgetItem* item = w.browser()->topLevelItem(bundle->sceneIndex)->child(bundle->viewIndex);
    QVERIFY(!item->text(3).contains(QString::fromUtf8("⚠")));
    QSignalSpy shown(&w, &MainWindow::viewShown);
    w.selectInstance(visible);
    w.setSelectedLabel(gts::VisibilityLabel::FullyOccluded);
    QVERIFY(shown.wait(20000));
    QVERIFY(w.currentBundle()->contradicted[std::size_t(visible)]);
    QVERIFY2(item->text(3).endsWith(QString::fromUtf8("⚠")), qPrintable(item->text(3)));
    QVERIFY(item->toolTip(3).contains("1 manual label is contradicted"));
    QVERIFY(item->parent()->text(3).endsWith(QString::fromUtf8("⚠")));
    const QString cell = w.instanceTable()
                             ->model()
                             ->index(visible, gts::ui::InstanceTableModel::Label)
                             .data()
                             .toString();
    QVERIFY2(cell.endsWith(QString::fromUtf8("⚠")), qPrintable(cell));
    // Undone, the flag goes.
    w.undoStack()->undo();
    QVERIFY(shown.wait(20000));
    QVERIFY(!w.currentBundle()->contradicted[std::size_t(visible)]);
    QVERIFY(!item->text(3).contains(QString::fromUtf8("⚠")));
  }

  void measuringTwoObservedPointsGivesTheirDistance() {
    MainWindow w;
    w.setErrorDialogsEnabled(false);
    w.show();
    open(w);
    const auto bundle = w.currentBundle();
    const gts::View& view = *bundle->view;
    // Two pixels of the middle row with depth, 200 px apart, and the points they observe.
    const int row = view.depth.rows / 2;
    auto observed = [&](int u) -> std::optional<Eigen::Vector3d> {
      const float z = view.depth.at<float>(row, u);
      if (!(z > 0)) return std::nullopt;
      if (!view.cloud.empty()) {
        const cv::Vec3f p = view.cloud.at<cv::Vec3f>(row, u);
        if (std::isfinite(p[2]) && p[2] > 0) return Eigen::Vector3d(p[0], p[1], p[2]);
      }
      return view.intrinsics.backproject(u, row, z);
    };
    int u1 = -1;
    for (int u = 50; u + 200 < view.depth.cols && u1 < 0; ++u)
      if (observed(u) && observed(u + 200)) u1 = u;
    QVERIFY(u1 >= 0);
    const double want = (*observed(u1 + 200) - *observed(u1)).norm();

    w.selectInstance(-1);
    w.action("actionMeasure")->trigger();
    QVERIFY(w.measure()->isMeasuring());
    QVERIFY(!w.isPlacing());
    gts::ui::ImageView* image = w.imageView();
    QTest::mouseClick(image, Qt::LeftButton, {}, image->pixelCentre(u1, row).toPoint());
    QCOMPARE(int(image->markers().size()), 1);
    QVERIFY(!w.measure()->distance());
    QTest::mouseClick(image, Qt::LeftButton, {}, image->pixelCentre(u1 + 200, row).toPoint());
    QVERIFY(w.measure()->distance());
    QVERIFY2(std::abs(*w.measure()->distance() - want) < 1e-6,
             qPrintable(QString("%1 vs %2").arg(*w.measure()->distance()).arg(want)));
    QCOMPARE(int(image->markers().size()), 2);
    QVERIFY(image->markers()[1].text.endsWith(" mm"));
    QVERIFY(w.statusBar()->currentMessage().startsWith("Distance "));
    QCOMPARE(w.selectedInstance(), -1);  // the clicks measured, they did not select
    // A third click starts over; M again ends the mode and takes the markers away.
    QTest::mouseClick(image, Qt::LeftButton, {}, image->pixelCentre(u1, row).toPoint());
    QCOMPARE(int(image->markers().size()), 1);
    QVERIFY(!w.measure()->distance());
    w.action("actionMeasure")->trigger();
    QVERIFY(!w.measure()->isMeasuring());
    QVERIFY(image->markers().empty());
    // Placing by point pairs ends a measurement (both take the image's clicks).
    w.action("actionMeasure")->trigger();
    w.selectInstance(0);
    w.startPlacement();
    QVERIFY(w.isPlacing());
    QVERIFY(!w.measure()->isMeasuring());
    w.cancelPlacement();
  }

  void badFolderKeepsDataset() {
    MainWindow w;
    w.setErrorDialogsEnabled(false);
    w.show();
    open(w);
    const gts::Dataset* before = w.dataset();
    const fs::path empty = fs::path(GTS_TEST_TMP) / "not_a_dataset";
    fs::create_directories(empty);
    QSignalSpy failed(&w, &MainWindow::openFailed);
    w.openDataset(QString::fromStdString(empty.string()));
    QVERIFY(failed.wait(20000));
    QVERIFY(w.lastError().contains("not_a_dataset"));
    QCOMPARE(w.dataset(), before);
    QCOMPARE(w.browser()->topLevelItemCount(), 3);
  }

  void theShownRowsOutliveTheDatasetTheyCameFrom() {
    // Opening another dataset lets the old one go while its view's rows are still on show (the
    // new first view is loading): painting them read a freed Dataset (a crash under ThreadSanitizer
    // in CI). The table now shares the dataset it names objects from.
    MainWindow w;
    w.setErrorDialogsEnabled(false);
    w.show();
    open(w);
    QAbstractItemModel* rows = w.instanceTable()->model();
    const QString name = rows->index(0, gts::ui::InstanceTableModel::Object).data().toString();
    QVERIFY(!name.isEmpty() && !name.startsWith("?"));

    QString paintedMeanwhile;
    connect(&w, &MainWindow::datasetOpened, this, [&] {
      w.instanceTable()->viewport()->repaint();
      paintedMeanwhile = rows->index(0, gts::ui::InstanceTableModel::Object).data().toString();
    });
    QSignalSpy shown(&w, &MainWindow::viewShown);
    w.openDataset(dataset_);
    QVERIFY(shown.wait(30000));
    QCOMPARE(paintedMeanwhile, name);

    // The model on its own: the dataset handed to it stays alive as long as it shows rows.
    gts::ui::InstanceTableModel model;
    std::shared_ptr<const gts::Dataset> dataset = gts::openDataset(dataset_.toStdString());
    const std::weak_ptr<const gts::Dataset> watch = dataset;
    model.setBundle(w.currentBundle(), std::move(dataset));
    QVERIFY(!watch.expired());
    QCOMPARE(model.index(0, gts::ui::InstanceTableModel::Object).data().toString(), name);
    model.setBundle(nullptr, nullptr);
    QVERIFY(watch.expired());
  }

  void theShortcutListFitsOnTheScreenScrollsAndFilters() {
    // F1's list was one message box taller than the screen: its second half could not be read.
    MainWindow w;
    w.resize(1600, 1000);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    const QList<QAction*> actions = w.findChildren<QAction*>();
    int withKeys = 0;
    for (const QAction* a : actions)
      withKeys += !a->shortcut().isEmpty() && !a->text().isEmpty();
    QVERIFY(withKeys > 30);
    gts::ui::ShortcutsDialog dialog(actions, &w);
    dialog.show();
    QVERIFY(QTest::qWaitForWindowExposed(&dialog));
    QVERIFY(dialog.frameGeometry().height() <= dialog.screen()->availableGeometry().height());
    QTableWidget* table = dialog.table();
    QCOMPARE(table->rowCount(), withKeys);
    // Every row can be reached: the last one scrolls into the table's view.
    QTableWidgetItem* last = table->item(table->rowCount() - 1, 1);
    table->scrollToItem(last);
    QVERIFY(table->viewport()->rect().contains(table->visualItemRect(last)));
    // Typing filters by key or by action.
    dialog.grab().save(out("shortcuts.png"));  // to look at
    QTest::keyClicks(dialog.filter(), "snap");
    QVERIFY(dialog.visibleRows() >= 1 && dialog.visibleRows() < withKeys);
    for (int r = 0; r < table->rowCount(); ++r)
      if (!table->isRowHidden(r)) QVERIFY(table->item(r, 1)->text().contains("Snap"));
  }

  void theViewsShareTheAreaSoTheImageIsLargest() {
    // Side by side at 1600 x 1000 left each view ~470 px wide, the image a third of its view.
    QCOMPARE(gts::ui::bestSplit({940, 900}, {640, 480}), Qt::Vertical);
    QCOMPARE(gts::ui::bestSplit({1740, 600}, {640, 480}), Qt::Horizontal);
    QCOMPARE(gts::ui::bestSplit({}, {640, 480}), Qt::Horizontal);
    MainWindow w;
    w.setErrorDialogsEnabled(false);
    w.resize(1600, 1000);
    w.show();
    open(w);
    QTRY_COMPARE(w.splitOrientation(), Qt::Vertical);
    // The image then fills most of its view's width or height.
    const QSize image = w.imageView()->imageSize();
    const double fill = std::max(w.imageView()->zoom() * image.width() / w.imageView()->width(),
                                 w.imageView()->zoom() * image.height() / w.imageView()->height());
    QVERIFY2(fill > 0.95, qPrintable(QString::number(fill)));
    // The Instances dock shows its Visible and Computed columns whole (they used to be cut off:
    // the left docks were 400 px wide whatever their columns needed).
    const gts::ui::InstanceTable* table = w.instanceTable();
    for (const int c :
         {int(gts::ui::InstanceTableModel::Fraction), int(gts::ui::InstanceTableModel::Rendered)}) {
      QVERIFY(!table->isColumnHidden(c));
      QTRY_VERIFY2_WITH_TIMEOUT(
          table->columnViewportPosition(c) >= 0 &&
              table->columnViewportPosition(c) + table->columnWidth(c) <=
                  table->viewport()->width(),
          qPrintable(QString("column %1 ends at %2 of %3")
                         .arg(c)
                         .arg(table->columnViewportPosition(c) + table->columnWidth(c))
                         .arg(table->viewport()->width())),
          5000);
    }
    // And the image still fills its view with the docks that wide.
    QTRY_VERIFY_WITH_TIMEOUT(
        std::max(w.imageView()->zoom() * image.width() / w.imageView()->width(),
                 w.imageView()->zoom() * image.height() / w.imageView()->height()) > 0.95,
        5000);
    w.resize(2400, 700);
    QTRY_COMPARE(w.splitOrientation(), Qt::Horizontal);
  }

  void noTwoActionsShareAShortcut() {
    // Run on this view once took Ctrl+D, which is also the fine nudge of a pose turn: Qt then
    // reports the key as ambiguous and neither action runs.
    MainWindow w;
    std::map<QString, QString> owner;
    for (const QAction* a : w.findChildren<QAction*>())
      for (const QKeySequence& k : a->shortcuts()) {
        const QString key = k.toString();
        const auto [it, fresh] = owner.emplace(key, a->objectName());
        QVERIFY2(fresh, qPrintable(key + " is taken by " + it->second + " and " + a->objectName()));
      }
    QVERIFY(owner.count("F5"));
  }

  void exportsAndReloadsIdentically() {
    MainWindow w;
    w.setErrorDialogsEnabled(false);
    w.show();
    open(w);
    const fs::path out = fs::path(GTS_TEST_TMP) / "exported_bop";
    fs::remove_all(out);
    QSignalSpy exported(&w, &MainWindow::exported);
    w.exportDataset("bop", QString::fromStdString(out.string()), false);
    QVERIFY(exported.wait(60000));
    auto reloaded = gts::openDataset(out);
    gts::NullProgress quiet;
    const auto cmp = gts::compareGroundTruth(*w.dataset(), *reloaded, {}, quiet);
    QVERIFY2(cmp.equal(), cmp.differences.empty() ? "" : cmp.differences.front().c_str());
    QCOMPARE(cmp.viewsCompared, int(w.dataset()->viewCount()));
    // The folder is not empty now: without force the export refuses and keeps it.
    QSignalSpy failed(&w, &MainWindow::exportFailed);
    w.exportDataset("bop", QString::fromStdString(out.string()), false);
    QVERIFY(failed.wait(20000));
    QVERIFY(fs::exists(out / "test"));
  }

  void importedHypothesesAreMatched() {
    MainWindow w;
    w.setErrorDialogsEnabled(false);
    w.show();
    open(w);
    // A view with at least four instances.
    const gts::Dataset& d = *w.dataset();
    int scene = -1, view = -1;
    for (std::size_t s = 0; s < d.scenes().size() && scene < 0; ++s)
      for (std::size_t v = 0; v < d.scenes()[s].views.size(); ++v)
        if (d.instances(s, v).size() >= 4) {
          scene = int(s), view = int(v);
          break;
        }
    QVERIFY(scene >= 0);
    const auto gt = d.instances(scene, view);
    std::set<int> present;
    for (const auto& g : gt)
      present.insert(g.objectId);
    int absent = 999;
    for (const auto& m : d.models())
      if (!present.count(m.id)) absent = m.id;

    // Perturbed ground truth: instance 0 exact (TP), instance 1 moved 10 cm (FP + miss),
    // instance 2 given another object's identity (FP + miss), the rest removed (misses).
    gts::HypothesisSet set;
    auto hyp = [&](const gts::GtInstance& g, double score) {
      gts::Hypothesis h;
      h.sceneId = d.scenes()[scene].id;
      h.viewId = d.scenes()[scene].views[view].id;
      h.objectId = g.objectId;
      h.pose = g.pose;
      h.score = score;
      return h;
    };
    set.add(hyp(gt[0], 0.9));
    gts::Hypothesis moved = hyp(gt[1], 0.8);
    moved.pose.translation() += Eigen::Vector3d(0.10, 0, 0);
    set.add(moved);
    gts::Hypothesis swapped = hyp(gt[2], 0.7);
    swapped.objectId = absent;
    set.add(swapped);
    const fs::path file = fs::path(GTS_TEST_TMP) / "perturbed_results.csv";
    gts::writeBopResults(file, set);

    QSignalSpy imported(&w, &MainWindow::hypothesesImported);
    QSignalSpy shown(&w, &MainWindow::viewShown);
    w.importResults(QString::fromStdString(file.string()));
    QVERIFY(imported.wait(20000));
    QCOMPARE(imported.front().front().toInt(), 3);
    shown.clear();
    w.showView(scene, view);
    QVERIFY(shown.wait(20000));
    const auto b = w.currentBundle();
    QCOMPARE(int(b->hypotheses.size()), 3);
    QVERIFY(b->hypotheses[0].status == gts::HypothesisStatus::TruePositive);
    QCOMPARE(b->hypotheses[0].matchedInstance, 0);
    QVERIFY(b->hypotheses[1].status == gts::HypothesisStatus::FalsePositive);
    QVERIFY(b->hypotheses[2].status == gts::HypothesisStatus::FalsePositive);
    int missed = 0;
    for (bool m : b->missed)
      missed += m;
    QCOMPARE(missed, int(gt.size()) - 1);
    QVERIFY(!b->missed[0]);
    // The file covers this one view: the Scores dock counts it alone (every other view's objects
    // used to count as missed), and says so.
    QTRY_VERIFY_WITH_TIMEOUT(
        w.scorePanel()->summary().contains(QString("over 1 of %1 views").arg(d.viewCount())),
        20000);
    QCOMPARE(w.scorePanel()->totals()[0].falseNegatives, int(gt.size()) - 1);
    QCOMPARE(w.hypothesisTable()->rowCount(), 3);
    // Imported results keep the columns they have in the Hypotheses dock: object, score and
    // status from the file and the labels; no detector's rule, which only a run gives.
    std::map<int, std::pair<QString, QString>> rows;  // hypothesis -> score, status
    for (int r = 0; r < 3; ++r) {
      const auto* table = w.hypothesisTable();
      rows[table->item(r, 0)->text().toInt()] = {table->item(r, 2)->text(),
                                                 table->item(r, 4)->text()};
      QVERIFY(table->item(r, 6)->text().isEmpty());
    }
    QCOMPARE(rows[0].first, QString("0.9"));
    QCOMPARE(rows[1].first, QString("0.8"));
    QCOMPARE(rows[2].first, QString("0.7"));
    QVERIFY(rows[0].second != rows[1].second);
    QCOMPARE(rows[1].second, rows[2].second);
    // Selecting the true positive selects its instance in every view.
    w.selectHypothesis(0);
    QCOMPARE(w.selectedInstance(), 0);
    QCOMPARE(w.imageView()->selectedHypothesis(), 0);
    // The breakdown dock says there is none for an imported result, rather than nothing.
    QVERIFY2(w.detectionBreakdown()->summary()->text().startsWith("Imported result"),
             qPrintable(w.detectionBreakdown()->summary()->text()));
    w.imageView()->grab().save(out("main_window_hypotheses_2d.png"));
    w.cloudView()->renderNow();
    w.cloudView()->grabFramebuffer().save(out("main_window_hypotheses_3d.png"));

    // Below a score threshold hypotheses are not declared: drawn dimmed, not counted.
    shown.clear();
    w.setScoreThreshold(0.85);
    QVERIFY(shown.wait(20000));
    QVERIFY(w.currentBundle()->hypotheses[0].status == gts::HypothesisStatus::TruePositive);
    QVERIFY(w.currentBundle()->hypotheses[1].status == gts::HypothesisStatus::NotDeclared);
    QVERIFY(!w.currentBundle()->hypotheses[1].declared);

    // A broken results file is reported, naming it, and the hypotheses stay.
    const fs::path bad = fs::path(GTS_TEST_TMP) / "broken_results.csv";
    std::ofstream(bad) << "scene_id,im_id,obj_id,score,R,t,time\n1,0,1,0.5,1 0 0,0 0 0,-1\n";
    QSignalSpy failed(&w, &MainWindow::importFailed);
    w.importResults(QString::fromStdString(bad.string()));
    QVERIFY(failed.wait(20000));
    QVERIFY(w.lastError().contains("broken_results.csv"));
    QCOMPARE(int(w.hypotheses()->size()), 3);

    // Save the project, open it in a new window: same dataset, results, threshold and view.
    const QString project = QString(GTS_TEST_TMP) + "/session.gtsproj";
    QVERIFY(w.saveProject(project));
    MainWindow again;
    again.setErrorDialogsEnabled(false);
    again.show();
    QSignalSpy projectOpened(&again, &MainWindow::projectOpened);
    QSignalSpy importedAgain(&again, &MainWindow::hypothesesImported);
    QSignalSpy shownAgain(&again, &MainWindow::viewShown);
    again.openProject(project);
    QVERIFY(projectOpened.wait(30000));
    QVERIFY(importedAgain.count() > 0 || importedAgain.wait(20000));
    QTRY_VERIFY_WITH_TIMEOUT(again.currentBundle() && again.currentBundle()->sceneIndex == scene &&
                                 again.currentBundle()->viewIndex == view &&
                                 again.currentBundle()->hypotheses.size() == 3,
                             30000);
    QCOMPARE(again.scoreThreshold(), 0.85);
    QCOMPARE(again.projectFile(), project);

    // A broken project file is reported naming it; nothing else changes.
    const QString broken = QString(GTS_TEST_TMP) + "/broken.gtsproj";
    std::ofstream(broken.toStdString()) << "{ not json";
    QSignalSpy failedProject(&again, &MainWindow::openFailed);
    again.openProject(broken);
    QCOMPARE(failedProject.count(), 1);
    QVERIFY(again.lastError().contains("broken.gtsproj"));
    QCOMPARE(again.projectFile(), project);

    // A view the results do not cover marks none of its objects missed.
    const int other = view == 0 ? 1 : 0;
    shownAgain.clear();
    again.showView(scene, other);
    QVERIFY(shownAgain.wait(20000));
    QVERIFY(!again.currentBundle()->view->instances.empty());
    for (bool m : again.currentBundle()->missed)
      QVERIFY(!m);
  }
};

int main(int argc, char** argv) {
  QSurfaceFormat::setDefaultFormat(QVTKOpenGLNativeWidget::defaultFormat());
  QApplication app(argc, argv);
  MainWindowTest test;
  return QTest::qExec(&test, argc, argv);
}

#include "test_main_window.moc"
