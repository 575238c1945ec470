// The main window with real widgets: opening a generated dataset through the same code path as
// File -> Open, walking views with the keyboard, the 3D view not blank, and the error path.
#include <QSignalSpy>
#include <QSurfaceFormat>
#include <QTreeWidget>
#include <QVTKOpenGLNativeWidget.h>
#include <QtTest>
#include <filesystem>

#include "gts/common/progress.h"
#include "gts/dataset/dataset.h"
#include "gts/synth/synthesize.h"
#include "gts/ui/cloud_view.h"
#include "gts/ui/main_window.h"

namespace fs = std::filesystem;

class MainWindowTest : public QObject {
  Q_OBJECT
 private:
  QString dataset_;

 private Q_SLOTS:
  void initTestCase() {
    const fs::path dir = fs::path(GTS_TEST_TMP) / "small";
    if (!fs::exists(dir / "gtstudio_dataset.json")) {
      gts::NullProgress quiet;
      gts::SynthOptions o = gts::SynthOptions::small();
      o.force = true;
      gts::synthesizeDataset(o, dir, quiet);
    }
    dataset_ = QString::fromStdString(dir.string());
  }

  void opensAndWalksViews() {
    gts::ui::MainWindow w;
    w.setErrorDialogsEnabled(false);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QSignalSpy opened(&w, &gts::ui::MainWindow::datasetOpened);
    QSignalSpy shown(&w, &gts::ui::MainWindow::viewShown);
    w.openDataset(dataset_);
    QVERIFY(opened.wait(20000));
    QVERIFY(w.dataset() != nullptr);
    QCOMPARE(w.browser()->topLevelItemCount(), 3);
    QVERIFY(shown.count() > 0 || shown.wait(20000));
    QVERIFY(w.currentView() != nullptr);
    QVERIFY(w.cloudView()->pointCount() > 10000);

    // Walk every view with Page Down; the last one wraps to the first.
    const int views = int(w.dataset()->viewCount());
    for (int i = 1; i < views; ++i) {
      shown.clear();
      QTest::keyClick(&w, Qt::Key_PageDown);
      QVERIFY(shown.wait(20000));
    }
    QCOMPARE(w.currentView()->sceneId, w.dataset()->scenes().back().id);

    // The 3D view shows the cloud: a grab is far from one flat colour.
    const QImage img = w.cloudView()->grabFramebuffer();
    QVERIFY(!img.isNull());
    img.save(QString(GTS_TEST_TMP) + "/main_window_cloud.png");
    QSet<QRgb> colours;
    for (int y = 0; y < img.height(); y += 7)
      for (int x = 0; x < img.width(); x += 7) colours.insert(img.pixel(x, y));
    QVERIFY2(colours.size() > 200, qPrintable(QString("only %1 colours").arg(colours.size())));
    w.grab().save(QString(GTS_TEST_TMP) + "/main_window.png");
  }

  void badFolderKeepsDataset() {
    gts::ui::MainWindow w;
    w.setErrorDialogsEnabled(false);
    w.show();
    QSignalSpy opened(&w, &gts::ui::MainWindow::datasetOpened);
    QSignalSpy failed(&w, &gts::ui::MainWindow::openFailed);
    w.openDataset(dataset_);
    QVERIFY(opened.wait(20000));
    const gts::Dataset* before = w.dataset();
    const fs::path empty = fs::path(GTS_TEST_TMP) / "not_a_dataset";
    fs::create_directories(empty);
    w.openDataset(QString::fromStdString(empty.string()));
    QVERIFY(failed.wait(20000));
    QVERIFY(w.lastError().contains("not_a_dataset"));
    QCOMPARE(w.dataset(), before);
    QCOMPARE(w.browser()->topLevelItemCount(), 3);
  }
};

int main(int argc, char** argv) {
  QSurfaceFormat::setDefaultFormat(QVTKOpenGLNativeWidget::defaultFormat());
  QApplication app(argc, argv);
  MainWindowTest test;
  return QTest::qExec(&test, argc, argv);
}

#include "test_main_window.moc"
