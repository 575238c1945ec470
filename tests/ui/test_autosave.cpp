// Autosave and crash recovery with a real crash: the test runs itself as a child process that
// opens a dataset (or a project), makes an edit with the keyboard and waits until the edit is
// autosaved; the parent then kills it with SIGKILL (no clean-up can run) and checks that a new
// window finds the sidecar, restores it, and shows the edit as unsaved work.
#include <QVTKOpenGLNativeWidget.h>
#include <QProcess>
#include <QSettings>
#include <QSignalSpy>
#include <QStandardPaths>
#include <QSurfaceFormat>
#include <QtTest>
#include <cstdio>
#include <filesystem>

#include "gts/annotate/document.h"
#include "gts/annotate/keys.h"
#include "gts/common/progress.h"
#include "gts/dataset/dataset.h"
#include "gts/io/open_dataset.h"
#include "gts/synth/synthesize.h"
#include "gts/ui/main_window.h"
#include "gts/ui/view_bundle.h"
#include "ui_test_support.h"

namespace fs = std::filesystem;
using gts::ui::MainWindow;

namespace {

QString datasetFolder() {
  return QString(GTS_TEST_TMP) + "/small-autosave";
}

// The label the child gives instance 0 of the first view: one it does not have already.
gts::VisibilityLabel editedLabel(gts::VisibilityLabel current) {
  return current == gts::VisibilityLabel::Ignore ? gts::VisibilityLabel::Visible
                                                 : gts::VisibilityLabel::Ignore;
}

// Child mode: open `path` (dataset or project), label instance 0 with a key press, print the
// autosave file once written, then wait to be killed.
int runChild(const QString& path) {
  MainWindow w;
  w.setErrorDialogsEnabled(false);
  w.setAutosaveInterval(200);
  w.show();
  QApplication::setActiveWindow(&w);
  bool edited = false;
  QObject::connect(&w, &MainWindow::viewShown, &w, [&] {
    if (edited) return;
    edited = true;
    w.selectInstance(0);
    const auto label = editedLabel(w.currentBundle()->view->instances[0].label);
    QTest::keyClick(&w, label == gts::VisibilityLabel::Ignore ? Qt::Key_4 : Qt::Key_1);
  });
  QObject::connect(&w, &MainWindow::autosaved, &w, [](const QString& file) {
    std::printf("AUTOSAVED %s\n", qPrintable(file));
    std::fflush(stdout);
  });
  if (path.endsWith(".gtsproj"))
    w.openProject(path);
  else
    w.openDataset(path);
  return QApplication::exec();
}

}  // namespace

class AutosaveTest : public QObject {
  Q_OBJECT
 private:
  // Runs the child on `path` until it reports an autosave, then kills it; returns the file.
  QString crashAfterAutosave(const QString& path) {
    QProcess child;
    child.setProcessChannelMode(QProcess::ForwardedErrorChannel);
    child.start(QCoreApplication::applicationFilePath(), {"--child", path});
    if (!child.waitForStarted(10000)) return {};
    QString file;
    QElapsedTimer timer;
    timer.start();
    while (file.isEmpty() && timer.elapsed() < 60000 && child.state() == QProcess::Running) {
      child.waitForReadyRead(500);
      while (child.canReadLine()) {
        const QString line = QString::fromUtf8(child.readLine()).trimmed();
        if (line.startsWith("AUTOSAVED ")) file = line.mid(10);
      }
    }
    child.kill();  // SIGKILL: no close event, no destructor, nothing cleaned up
    child.waitForFinished(10000);
    return file;
  }

  // The label of instance 0 of the first view in `w`'s corrected ground truth.
  static gts::VisibilityLabel firstLabel(const MainWindow& w) {
    return w.document()->instances(0, 0).at(0).label;
  }

 private Q_SLOTS:
  void initTestCase() {
    gts::uitest::syntheticDataset("small-autosave", gts::SynthOptions::small());
    QSettings().remove("session/autosaves");
  }

  void restoresUntitledWorkAfterKill() {
    const auto source = gts::openDataset(datasetFolder().toStdString());
    const auto original = source->instances(0, 0).at(0).label;
    QVERIFY(MainWindow::recoverableAutosave().isEmpty());

    const QString sidecar = crashAfterAutosave(datasetFolder());
    QVERIFY2(!sidecar.isEmpty(), "the child never autosaved");
    QVERIFY(QFileInfo::exists(sidecar));
    QCOMPARE(MainWindow::recoverableAutosave(), sidecar);

    MainWindow w;
    w.setErrorDialogsEnabled(false);
    w.show();
    QSignalSpy opened(&w, &MainWindow::projectOpened);
    QVERIFY(w.restoreAutosave(sidecar));
    QVERIFY(opened.wait(30000));
    QVERIFY(w.projectFile().isEmpty());  // untitled work stays untitled
    QVERIFY(firstLabel(w) == editedLabel(original));
    QVERIFY(w.document()->instances(0, 0).at(0).provenance == gts::Provenance::Manual);
    QVERIFY(w.hasUnsavedChanges());
    QVERIFY(w.windowTitle().contains("restored"));
    // The source dataset was never written.
    QVERIFY(gts::openDataset(datasetFolder().toStdString())->instances(0, 0).at(0).label ==
            original);

    // Saving the restored work ends the recovery: no sidecar, nothing offered next time.
    const QString project = QString(GTS_TEST_TMP) + "/restored.gtsproj";
    QVERIFY(w.saveProject(project));
    QVERIFY(!w.hasUnsavedChanges());
    QVERIFY(!QFileInfo::exists(sidecar));
    QVERIFY(MainWindow::recoverableAutosave().isEmpty());
  }

  void restoresProjectWorkAfterKill() {
    // A saved project without edits, then a session on it that dies after an autosave.
    const QString project = QString(GTS_TEST_TMP) + "/crashing.gtsproj";
    {
      MainWindow w;
      w.setErrorDialogsEnabled(false);
      QSignalSpy shown(&w, &MainWindow::viewShown);
      w.openDataset(datasetFolder());
      QVERIFY(shown.wait(30000));
      QVERIFY(w.saveProject(project));
    }
    QFile::remove(project + ".autosave");
    const auto original = gts::openDataset(datasetFolder().toStdString())->instances(0, 0)[0].label;

    const QString sidecar = crashAfterAutosave(project);
    QCOMPARE(sidecar, project + ".autosave");  // the sidecar sits beside the project
    QCOMPARE(MainWindow::autosaveOf(project), sidecar);

    MainWindow w;
    w.setErrorDialogsEnabled(false);
    w.show();
    QSignalSpy opened(&w, &MainWindow::projectOpened);
    QVERIFY(w.restoreAutosave(MainWindow::recoverableAutosave()));
    QVERIFY(opened.wait(30000));
    QCOMPARE(w.projectFile(), project);  // restored into the project it belongs to
    QVERIFY(firstLabel(w) == editedLabel(original));
    QVERIFY(w.hasUnsavedChanges());

    // Closing normally without saving (no dialogs here: the answer is "discard")
    // removes the sidecar, and the project on disk still has the unedited label.
    QVERIFY(w.close());
    QVERIFY(!QFileInfo::exists(sidecar));
    MainWindow again;
    again.setErrorDialogsEnabled(false);
    QSignalSpy reopened(&again, &MainWindow::projectOpened);
    again.openProject(project);
    QVERIFY(reopened.wait(30000));
    QVERIFY(firstLabel(again) == original);
  }

  void aRunningSessionsSidecarIsNotOffered() {
    // Another GT Studio still at work (here: a window of this process, which holds the lock as
    // any live process does) is no crash: its sidecar is not offered, and a second window on
    // the same dataset writes a sidecar of its own instead of overwriting the first's.
    MainWindow a, b;
    for (MainWindow* w : {&a, &b}) {
      w->setErrorDialogsEnabled(false);
      w->show();
      QSignalSpy shown(w, &MainWindow::viewShown);
      w->openDataset(datasetFolder());
      QVERIFY(shown.wait(30000));
      QApplication::setActiveWindow(w);
      w->selectInstance(0);
      shown.clear();
      w->setSelectedLabel(editedLabel(firstLabel(*w)));
      QVERIFY(shown.wait(20000));
      QVERIFY(w->autosaveNow());
    }
    QVERIFY(QFileInfo::exists(a.autosaveFile()) && QFileInfo::exists(b.autosaveFile()));
    QVERIFY(a.autosaveFile() != b.autosaveFile());
    QVERIFY(MainWindow::recoverableAutosave().isEmpty());
    // Closed normally, each removes only its own.
    const QString bFile = b.autosaveFile();
    QVERIFY(a.close());
    QVERIFY(QFileInfo::exists(bFile));
    QVERIFY(b.close());
    QVERIFY(!QFileInfo::exists(bFile));
    QVERIFY(MainWindow::recoverableAutosave().isEmpty());
  }

  void autosavesOnlyWhileThereAreChanges() {
    MainWindow w;
    w.setErrorDialogsEnabled(false);
    w.show();
    QApplication::setActiveWindow(&w);
    QSignalSpy shown(&w, &MainWindow::viewShown);
    w.openDataset(datasetFolder());
    QVERIFY(shown.wait(30000));
    QVERIFY(!w.autosaveNow());  // nothing changed: nothing written
    QVERIFY(!QFileInfo::exists(w.autosaveFile()));
    // Untitled work autosaves where the README says: ~/.local/share/gtstudio/autosave/ (it was
    // the application data folder, .../gtstudio/<application>/autosave).
    QVERIFY2(w.autosaveFile().startsWith(
                 QStandardPaths::writableLocation(QStandardPaths::GenericDataLocation) +
                 "/gtstudio/autosave/"),
             qPrintable(w.autosaveFile()));
    w.selectInstance(0);
    shown.clear();
    QTest::keyClick(&w, Qt::Key_3);
    QVERIFY(shown.wait(20000));
    // The view change after the edit autosaved already.
    QTRY_VERIFY_WITH_TIMEOUT(QFileInfo::exists(w.autosaveFile()), 5000);
    // Undo back to the saved state: the sidecar has nothing to recover and goes.
    shown.clear();
    QTest::keyClick(&w, Qt::Key_Z, Qt::ControlModifier);
    QVERIFY(shown.wait(20000));
    QTRY_VERIFY_WITH_TIMEOUT(!QFileInfo::exists(w.autosaveFile()), 5000);
    QCOMPARE(w.autosaveInterval(), 30000);  // the default the issue asks for
  }
};

int main(int argc, char** argv) {
  QSurfaceFormat::setDefaultFormat(QVTKOpenGLNativeWidget::defaultFormat());
  QApplication app(argc, argv);
  QApplication::setOrganizationName("gtstudio-tests");
  QApplication::setApplicationName("test_autosave");
  if (argc == 3 && QString(argv[1]) == "--child") return runChild(QString(argv[2]));
  AutosaveTest test;
  return QTest::qExec(&test, argc, argv);
}

#include "test_autosave.moc"
