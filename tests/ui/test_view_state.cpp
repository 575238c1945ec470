// One state for the view the user is on: when a view cannot be loaded, the browser, the docks,
// both views and the target of every edit agree that it is that view, shown empty with its error
// — no key or click edits an instance of the view that was shown before. And an exception that
// escapes an event handler costs one action, not the program.
#include <QVTKOpenGLNativeWidget.h>
#include <QSignalSpy>
#include <QSurfaceFormat>
#include <QTimer>
#include <QTreeWidget>
#include <QUndoStack>
#include <QtTest>
#include <filesystem>
#include <stdexcept>

#include "gts/annotate/document.h"
#include "gts/dataset/dataset.h"
#include "gts/io/open_dataset.h"
#include "gts/synth/synthesize.h"
#include "gts/ui/application.h"
#include "gts/ui/image_view.h"
#include "gts/ui/instance_table.h"
#include "gts/ui/main_window.h"
#include "gts/ui/view_bundle.h"
#include "ui_test_support.h"

namespace fs = std::filesystem;
using gts::ui::MainWindow;

class ViewStateTest : public QObject {
  Q_OBJECT
 private Q_SLOTS:
  void brokenViewIsShownEmptyAndTakesNoEdits() {
    // A copy of the generated dataset whose second view has a truncated cloud.
    const fs::path source =
        gts::uitest::syntheticDataset("small-view-state", gts::SynthOptions::small()).toStdString();
    const fs::path dir = fs::path(GTS_TEST_TMP) / "broken_view";
    fs::remove_all(dir);
    fs::copy(source, dir, fs::copy_options::recursive);

    // Broken before the window opens: cutting it after raced with the window building that
    // view ahead (a finished build kept the good cloud, one mid-read saw half a file).
    const fs::path cloud = gts::openDataset(dir)->scenes()[0].views[1].cloud;
    fs::resize_file(cloud, fs::file_size(cloud) / 3);
    MainWindow w;
    QVERIFY(gts::uitest::openInWindow(w, QString::fromStdString(dir.string())));
    QSignalSpy shown(&w, &MainWindow::viewShown);
    QCOMPARE(w.dataset()->scenes()[0].views[1].cloud, cloud);
    w.selectInstance(0);
    QCOMPARE(w.selectedInstance(), 0);

    QSignalSpy failed(&w, &MainWindow::viewLoadFailed);
    QTest::keyClick(&w, Qt::Key_PageDown);  // to the broken view
    QVERIFY(failed.wait(20000));
    QCOMPARE(failed.front().at(0).toInt(), 0);
    QCOMPARE(failed.front().at(1).toInt(), 1);
    QVERIFY(w.lastError().contains(QString::fromStdString(cloud.filename().string())));

    // Everything shows the broken view, empty.
    QVERIFY(w.currentBundle() == nullptr);
    QCOMPARE(w.selectedInstance(), -1);
    QCOMPARE(w.instanceTable()->model()->rowCount(), 0);
    QTreeWidgetItem* item = w.browser()->currentItem();
    QVERIFY(item != nullptr);
    QCOMPARE(item->data(0, Qt::UserRole).toPoint(), QPoint(0, 1));
    QVERIFY(item->toolTip(0).contains("Cannot be loaded"));
    QVERIFY(w.imageView()->placeholderText().contains("cannot be loaded"));
    QTest::qWait(300);  // let the 3D view render its empty scene
    w.grab().save(QString(GTS_TEST_TMP) + "/broken_view.png");

    // Label keys, "next instance" and "next needing review" have nothing to act on.
    for (Qt::Key key : {Qt::Key_1, Qt::Key_4, Qt::Key_N, Qt::Key_3})
      QTest::keyClick(&w, key);
    QTest::qWait(200);
    QVERIFY(!w.undoStack()->canUndo());
    QCOMPARE(w.selectedInstance(), -1);
    QVERIFY(w.document()->changeLog().empty());

    // Going on steps past it; the next view loads and edits land there.
    shown.clear();
    QTest::keyClick(&w, Qt::Key_PageDown);
    QVERIFY(shown.wait(20000));
    QVERIFY(w.currentBundle() != nullptr);
    QCOMPARE(w.currentBundle()->viewIndex, 2);
    QVERIFY(w.browser()->currentItem()->toolTip(0).isEmpty());
    QVERIFY(item->toolTip(0).contains("Cannot be loaded"));  // the broken one stays marked
    w.selectInstance(0);
    shown.clear();
    QTest::keyClick(&w, Qt::Key_4);
    QVERIFY(shown.wait(20000));
    QVERIFY(w.undoStack()->canUndo());
    QCOMPARE(int(w.document()->changeLog().size()), 1);
    QCOMPARE(w.document()->changeLog().entries().front().change.viewId,
             w.dataset()->scenes()[0].views[2].id);
    QVERIFY(w.currentBundle()->view->instances[0].label == gts::VisibilityLabel::Ignore);
  }

  // An exception escaping a slot (a library's cv::Exception, say) used to pass through Qt's event
  // loop and end the program with the user's unsaved work; the application catches it, and the
  // window says so.
  void anExceptionInASlotCostsOneActionNotTheProgram() {
    auto* app = qobject_cast<gts::ui::Application*>(QCoreApplication::instance());
    QVERIFY(app != nullptr);
    MainWindow w;
    w.setErrorDialogsEnabled(false);
    QObject::connect(app, &gts::ui::Application::unexpectedError, &w,
                     [&w](const QString& message) { w.showUnexpectedError(message); });
    QSignalSpy reported(app, &gts::ui::Application::unexpectedError);
    QTimer::singleShot(0, &w, [] { throw std::runtime_error("OpenCV(4.6.0) assertion failed"); });
    QVERIFY(reported.wait(5000));
    QVERIFY(w.lastError().contains("assertion failed"));
    QVERIFY(w.lastError().contains("your corrections are kept"));
  }
};

int main(int argc, char** argv) {
  QSurfaceFormat::setDefaultFormat(QVTKOpenGLNativeWidget::defaultFormat());
  gts::ui::Application app(argc, argv);  // the GUI's own, as gtstudio runs it
  ViewStateTest test;
  return QTest::qExec(&test, argc, argv);
}

#include "test_view_state.moc"
