// Background jobs: the manager's rules (what supersedes, what is refused, what runs alongside),
// one status bar row per job with its own Cancel, and the window's real jobs under those rules:
// each of these was a bug when every job shared one progress bar, one Cancel token and a set of
// busy flags.
#include <QVTKOpenGLNativeWidget.h>
#include <QLabel>
#include <QProgressBar>
#include <QPushButton>
#include <QSignalSpy>
#include <QStatusBar>
#include <QSurfaceFormat>
#include <QThreadPool>
#include <QTreeWidget>
#include <QtTest>
#include <atomic>
#include <chrono>
#include <filesystem>
#include <thread>

#include "gts/dataset/dataset.h"
#include "gts/ui/job_manager.h"
#include "gts/ui/jobs_bar.h"
#include "gts/ui/main_window.h"
#include "gts/ui/navigation_controller.h"
#include "gts/ui/review_survey.h"
#include "ui_test_support.h"

namespace fs = std::filesystem;
using gts::ui::Job;
using gts::ui::JobKind;
using gts::ui::JobManager;
using gts::ui::JobPtr;
using gts::ui::JobsBar;
using gts::ui::JobState;
using gts::ui::MainWindow;

namespace {
QString rowName(const JobsBar& bar, int i) {
  QWidget* row = bar.row(i);
  auto* label = row ? row->findChild<QLabel*>("JobName") : nullptr;
  return label ? label->accessibleName() : QString();  // the text may be elided
}

// GTS_TEST_TMP/<name>, empty: where a test exports to.
fs::path freshOutput(const char* name) {
  const fs::path out = fs::path(GTS_TEST_TMP) / name;
  fs::remove_all(out);
  return out;
}

// Keeps every thread of a lane busy, with `more` tasks queued behind, until released (at the
// latest when it goes, even when a check failed before).
class Occupied {
 public:
  Occupied(QThreadPool* lane, int more) : lane_(lane) {
    for (int i = 0; i < lane->maxThreadCount() + more; ++i)
      lane->start([flag = release_] {
        while (!*flag)
          std::this_thread::sleep_for(std::chrono::milliseconds(10));
      });
  }
  ~Occupied() {
    release();
    lane_->waitForDone();
  }
  void release() { *release_ = true; }

 private:
  QThreadPool* lane_;
  std::shared_ptr<std::atomic<bool>> release_ = std::make_shared<std::atomic<bool>>(false);
};

// The status bar row of the job named `name`, or null.
QWidget* rowOf(const JobsBar& bar, const QString& name) {
  for (int i = 0; i < bar.rowCount(); ++i)
    if (rowName(bar, i) == name) return bar.row(i);
  return nullptr;
}
}  // namespace

class JobsTest : public QObject {
  Q_OBJECT
 private:
  QString dataset_;

 private Q_SLOTS:
  void initTestCase() {
    dataset_ = gts::uitest::syntheticDataset("small-jobs", gts::SynthOptions::small());
  }

  void rulesSupersedeRefuseAndRunAlongside() {
    JobManager jobs;
    const JobPtr exportJob = jobs.start(JobKind::Export, "export", true);
    QVERIFY(exportJob);
    // Opening a dataset leaves the export alone (it used to cancel whatever token was current).
    const JobPtr open = jobs.start(JobKind::Open, "open", true);
    QVERIFY(open);
    QVERIFY(!exportJob->cancelled());
    QVERIFY(jobs.isCurrent(exportJob));
    // A second export, and the labels, are refused while the export runs; so is an export
    // while the labels run.
    QString why;
    QVERIFY(!jobs.start(JobKind::Export, "export 2", true, &why));
    QVERIFY(why.contains("export"));
    QVERIFY(!jobs.start(JobKind::AutoLabel, "labels", true, &why));
    QVERIFY(jobs.finish(exportJob, JobState::Finished));
    const JobPtr labels = jobs.start(JobKind::AutoLabel, "labels", true);
    QVERIFY(labels);
    QVERIFY(!jobs.start(JobKind::Export, "export 3", true, &why));
    QVERIFY(why.contains("automatic labels"));
    // A newer view load supersedes the older: cancelled at once, its result dropped.
    const JobPtr a = jobs.start(JobKind::ViewLoad, "view a", false);
    const JobPtr b = jobs.start(JobKind::ViewLoad, "view b", false);
    QVERIFY(a->cancelled());
    QVERIFY(a->state() == JobState::Superseded);
    QVERIFY(!jobs.finish(a, JobState::Finished));
    QVERIFY(jobs.finish(b, JobState::Finished));
    // A new open supersedes the work on the old dataset: the labels and the older open.
    const JobPtr reopen = jobs.start(JobKind::Open, "open again", true);
    QVERIFY(labels->cancelled() && open->cancelled());
    QCOMPARE(int(jobs.active().size()), 1);
    QCOMPARE(jobs.active().front(), reopen);
    // Training and detection refuse each other and themselves, and run beside an export.
    QVERIFY(jobs.finish(reopen, JobState::Finished));
    const JobPtr exporting = jobs.start(JobKind::Export, "export 4", true);
    const JobPtr train = jobs.start(JobKind::Train, "train", true);
    QVERIFY(train && exporting);
    QVERIFY(!jobs.start(JobKind::Detect, "detect", true, &why));
    QVERIFY(why.contains("trained"));
    QVERIFY(!jobs.start(JobKind::Train, "train 2", true, &why));
    QVERIFY(jobs.finish(train, JobState::Finished));
    const JobPtr detect = jobs.start(JobKind::Detect, "Detecting in scene 1", true);
    QVERIFY(detect);
    QVERIFY(!jobs.start(JobKind::Detect, "detect 2", true, &why));
    QVERIFY(why.contains("Detecting in scene 1"));
    QVERIFY(!jobs.start(JobKind::Train, "train 3", true, &why));
    // Cancel is announced once, so an owner can end its job without waiting for its worker.
    QSignalSpy asked(&jobs, &JobManager::cancelRequested);
    jobs.cancel(detect);
    jobs.cancel(detect);
    QCOMPARE(asked.count(), 1);
    QVERIFY(!exporting->cancelled());
    // Saving results runs beside a detection and an export; a second save is refused.
    const JobPtr save = jobs.start(JobKind::SaveResults, "Saving the results as a.csv", false);
    QVERIFY(save && jobs.isCurrent(detect));
    QVERIFY(jobs.lane(JobKind::SaveResults) == jobs.lane(JobKind::Export));  // a long job
    QVERIFY(!jobs.start(JobKind::SaveResults, "save 2", false, &why));
    QVERIFY(why.contains("a.csv"));
    // A dataset open supersedes a detection, not an export or a save (each writes a snapshot).
    const JobPtr open3 = jobs.start(JobKind::Open, "open 3", true);
    QVERIFY(!jobs.isCurrent(detect));
    QVERIFY(jobs.isCurrent(exporting));
    QVERIFY(jobs.isCurrent(save) && !save->cancelled());
    QVERIFY(jobs.finish(save, JobState::Finished));
    // The review survey runs beside anything on a lane of its own, without a status bar row;
    // a newer survey supersedes it, and so does a dataset open. It does not make the manager
    // busy (it waits for a window free of every other job).
    const JobPtr survey = jobs.start(JobKind::Survey, "survey", true);
    QVERIFY(survey && !survey->shown());
    QVERIFY(jobs.lane(JobKind::Survey) != jobs.lane(JobKind::Detect) &&
            jobs.lane(JobKind::Survey) != jobs.lane(JobKind::ViewLoad));
    QCOMPARE(jobs.lane(JobKind::Survey)->maxThreadCount(), 1);
    const JobPtr survey2 = jobs.start(JobKind::Survey, "survey 2", true);
    QVERIFY(survey->cancelled() && jobs.isCurrent(survey2));
    QVERIFY(jobs.finish(exporting, JobState::Finished) && jobs.finish(open3, JobState::Finished));
    QVERIFY(!jobs.busy());
    jobs.start(JobKind::Open, "open 4", true);
    QVERIFY(jobs.busy() && !jobs.isCurrent(survey2));
  }

  void theFirstJobToFinishLeavesTheOthersRowAndCancel() {
    JobManager jobs;
    JobsBar bar(&jobs);
    const JobPtr first = jobs.start(JobKind::Export, "Exporting to /tmp/x", true);
    const JobPtr second = jobs.start(JobKind::Open, "Opening /tmp/y", true);
    jobs.start(JobKind::Prefetch, "Preparing the next view", false);  // not shown
    QCOMPARE(bar.rowCount(), 2);
    second->report(0.5, "half way");
    QTest::qWait(250);  // the bar shows progress ten times a second
    auto* secondBar = rowOf(bar, "Opening /tmp/y")->findChild<QProgressBar*>("JobProgress");
    QCOMPARE(secondBar->value(), 500);
    // Cancel on a row cancels that row's job only.
    rowOf(bar, "Opening /tmp/y")->findChild<QPushButton*>("JobCancel")->click();
    QVERIFY(second->cancelled());
    QVERIFY(!first->cancelled());
    // The first to finish takes only its own row away.
    jobs.finish(second, JobState::Cancelled);
    QCOMPARE(bar.rowCount(), 1);
    QWidget* left = rowOf(bar, "Exporting to /tmp/x");
    QVERIFY(left);
    QVERIFY(left->findChild<QPushButton*>("JobCancel")->isEnabled());
    jobs.finish(first, JobState::Finished);
    QCOMPARE(bar.rowCount(), 0);
  }

  void openingADatasetLeavesARunningExportAlone() {
    MainWindow w;
    QVERIFY(gts::uitest::openInWindow(w, dataset_));
    const fs::path out = freshOutput("export_during_open");
    QSignalSpy exported(&w, &MainWindow::exported);
    QSignalSpy failed(&w, &MainWindow::exportFailed);
    w.exportCorrected(QString::fromStdString(out.string()), true, false, false);
    QSignalSpy opened(&w, &MainWindow::datasetOpened);
    w.openDataset(dataset_);
    QVERIFY(exported.wait(120000));
    QCOMPARE(failed.count(), 0);
    QVERIFY(fs::exists(out / "willow-vis"));
    QVERIFY(opened.count() == 1 || opened.wait(30000));
  }

  void aViewSwitchKeepsTheExportsRowAndCancel() {
    MainWindow w;
    QVERIFY(gts::uitest::openInWindow(w, dataset_));
    const fs::path out = freshOutput("export_during_switch");
    QSignalSpy exported(&w, &MainWindow::exported);
    w.exportCorrected(QString::fromStdString(out.string()), false, true, false);
    const QString name =
        "Exporting the corrected ground truth to " + QString::fromStdString(out.string());
    QVERIFY(rowOf(*w.jobsBar(), name));
    // Going to another view leaves the export's row and Cancel (a view switch used to hide
    // both). The view's load is held back here (its lane is kept busy), so that it runs long
    // enough for a row of its own: a quick load gets none.
    Occupied busyLane(w.jobs()->lane(JobKind::ViewLoad), 0);
    QSignalSpy shown(&w, &MainWindow::viewShown);
    w.showView(0, 3);  // not built ahead (a view built ahead is shown at once, with no load)
    const QString load = "Loading T_01_synth, view 3";
    QVERIFY(!rowOf(*w.jobsBar(), load));  // not yet: most loads are over before it would help
    QTRY_VERIFY_WITH_TIMEOUT(rowOf(*w.jobsBar(), load), 3000);
    // The status line and the row each appear after Job::kQuietMs, on timers of their own
    // (under TSan the row's fired first once: the line followed a moment later).
    QTRY_VERIFY_WITH_TIMEOUT(
        w.statusBar()->findChild<QLabel*>("StatusLabel")->text().startsWith(load), 3000);
    QWidget* row = rowOf(*w.jobsBar(), name);
    QVERIFY(row);
    for (int i = 0; i < w.jobsBar()->rowCount(); ++i)  // only the newest view load has a row
      QVERIFY(rowName(*w.jobsBar(), i) == name || rowName(*w.jobsBar(), i) == load);
    QVERIFY(w.jobsBar()->isVisibleTo(&w));
    auto* cancel = row->findChild<QPushButton*>("JobCancel");
    QVERIFY(cancel && cancel->isVisibleTo(&w) && cancel->isEnabled());
    busyLane.release();
    QVERIFY(shown.wait(30000));
    QVERIFY(!rowOf(*w.jobsBar(), load));
    QVERIFY(rowOf(*w.jobsBar(), name) || !exported.isEmpty());
    w.grab().save(QString(GTS_TEST_TMP) + "/jobs_during_export.png");  // to look at
    QVERIFY(exported.wait(120000));
    QVERIFY(!rowOf(*w.jobsBar(), name));
  }

  void aPassingMessageIsNeverDrawnOverTheViewsLine() {
    MainWindow w;
    w.setErrorDialogsEnabled(false);
    w.resize(1600, 1000);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    auto* line = w.findChild<QLabel*>("StatusLabel");
    QVERIFY(line && line->isVisible());
    w.statusBar()->showMessage("a passing message", 3000);  // outlasts a slow (sanitizer) run
    // A job's row appearing and going re-lays the status bar out: the line stays hidden.
    const JobPtr job = w.jobs()->start(JobKind::Export, "Exporting to /tmp/z", true);
    QTest::qWait(50);
    QVERIFY(!line->isVisible());
    w.jobs()->finish(job, JobState::Finished);
    QTest::qWait(50);
    QVERIFY(!line->isVisible());
    w.statusBar()->clearMessage();
    QVERIFY(line->isVisible());  // back once the message goes
  }

  void theStatusLineDoesNotGoBackToAFinishedJob() {
    MainWindow w;
    QVERIFY(gts::uitest::openInWindow(w, dataset_));
    const fs::path out = freshOutput("export_status");
    QSignalSpy exported(&w, &MainWindow::exported);
    w.exportCorrected(QString::fromStdString(out.string()), false, true, false);
    QVERIFY(exported.wait(120000));
    // Once "Exported …" passes, the status line does not say "Exporting …" again (an export
    // used to write that into the permanent label, which came back after the message).
    w.statusBar()->clearMessage();
    QVERIFY(!w.findChild<QLabel*>("StatusLabel")->text().contains("Exporting"));
  }

  void anExportIsRefusedWhileTheLabelsAreComputed() {
    MainWindow w;
    QVERIFY(gts::uitest::openInWindow(w, dataset_));
    QSignalSpy labelled(&w, &MainWindow::datasetAutoLabelled);
    QSignalSpy failed(&w, &MainWindow::exportFailed);
    w.autoLabelDataset();
    const fs::path out = freshOutput("export_during_labels");
    w.exportCorrected(QString::fromStdString(out.string()), true, true, false);
    QCOMPARE(failed.count(), 1);  // at once, before anything is written
    QVERIFY(failed.front().front().toString().contains("automatic labels"));
    QVERIFY(labelled.wait(120000));
    QVERIFY(labelled.front().front().toInt() >= 0);
    QVERIFY(!fs::exists(out));
  }

  void aViewLoadIsNotHeldBackByLongJobs() {
    // Long jobs each hold a thread for as long as they run; with one pool of one thread per core
    // an export and a detection left a view load waiting until one of them ended.
    MainWindow w;
    QVERIFY(gts::uitest::openInWindow(w, dataset_));
    QThreadPool* longLane = w.jobs()->lane(JobKind::Export);
    QCOMPARE(longLane, w.jobs()->lane(JobKind::Detect));
    QVERIFY(longLane != w.jobs()->lane(JobKind::ViewLoad));
    Occupied busyLane(longLane, 1);
    QSignalSpy shown(&w, &MainWindow::viewShown);
    w.showView(0, 2);
    QVERIFY(shown.wait(20000));  // while the long lane is still full
    QCOMPARE(shown.front().at(1).toInt(), 2);
  }

  void aViewBuiltAheadShowsWithoutALoad() {
    // Stepping to the view built ahead went through a view-load job, which first drew
    // "Loading ..." and the job's row: a repaint of the whole window before the view's own.
    MainWindow w;
    QVERIFY(gts::uitest::openInWindow(w, dataset_));
    gts::ui::NavigationController* nav = w.navigation();
    QTRY_VERIFY_WITH_TIMEOUT(nav->builder()->ready(0, 1, nav->inputFor(0, 1)) != nullptr, 30000);
    QSignalSpy shown(&w, &MainWindow::viewShown);
    w.showView(0, 1);
    QVERIFY(!w.jobs()->running(JobKind::ViewLoad));
    QCoreApplication::processEvents();  // one turn of the event loop
    QCOMPARE(shown.count(), 1);
    QCOMPARE(w.currentBundle()->viewIndex, 1);
    // A view not built ahead still loads as a job, and a newer step drops an older one.
    shown.clear();
    w.showView(0, 3);
    QVERIFY(w.jobs()->running(JobKind::ViewLoad));
    w.showView(0, 1);  // built, shown at once: the load of view 3 must not land after it
    QVERIFY(!w.jobs()->running(JobKind::ViewLoad));
    QTest::qWait(2000);
    QCOMPARE(shown.count(), 1);
    QCOMPARE(w.currentBundle()->viewIndex, 1);
  }

  void theReviewColumnCountsViewsNeverShown() {
    // Each view's cell said only how many labels are unknown (none on a generated dataset)
    // until the view was shown; the survey measures the others while the window is idle.
    MainWindow w;
    QSignalSpy surveyed(w.navigation()->survey(), &gts::ui::ReviewSurvey::finished);
    QVERIFY(gts::uitest::openInWindow(w, dataset_));
    QVERIFY(surveyed.wait(120000));
    const int views = int(w.dataset()->viewCount());
    QCOMPARE(surveyed.front().at(0).toInt(), views - 1);  // all but the one shown
    QCOMPARE(w.navigation()->survey()->remaining(), 0);
    // It used the idle lane and left the dataset's cache of views as the user's walk made it.
    QVERIFY(w.dataset()->cachedViewCount() <= 2);  // the view shown and the one built ahead
    // Each view's cell says what building it says.
    int counted = 0;
    for (int s = 0; s < int(w.dataset()->scenes().size()); ++s)
      for (int v = 0; v < int(w.dataset()->scenes()[std::size_t(s)].views.size()); ++v) {
        const auto b = w.navigation()->builder()->build(s, v, w.navigation()->inputFor(s, v));
        const gts::ui::ReviewCount count = gts::ui::reviewCountOf(*b);
        QTreeWidgetItem* item = w.browser()->topLevelItem(s)->child(v);
        QCOMPARE(item->data(3, Qt::UserRole).toInt(), count.review);
        QCOMPARE(item->text(3).section(' ', 0, 0),
                 count.review ? QString::number(count.review) : QString());
        if (!(s == 0 && v == 0)) counted += count.review;
      }
    QVERIFY(counted > 0);  // without the survey these views would all read 0
    // An edit of the view shown changes no other view: nothing is measured again.
    surveyed.clear();
    QSignalSpy shown(&w, &MainWindow::viewShown);
    w.selectInstance(0);
    w.setSelectedLabel(gts::VisibilityLabel::Ignore);
    QVERIFY(shown.wait(20000));
    QCOMPARE(w.navigation()->survey()->remaining(), 0);
    QVERIFY(!surveyed.wait(2 * gts::ui::ReviewSurvey::kIdleMs + 500));
    // A pose edit moves the instance in every view of the scene: those views are measured again.
    const int sceneViews = int(w.dataset()->scenes()[0].views.size());
    QVERIFY(sceneViews > 1);
    shown.clear();
    w.selectInstance(0);
    w.nudgeSelected(Eigen::Vector3d(0.05, 0, 0), Eigen::Vector3d::Zero());
    QVERIFY(shown.wait(20000));
    QCOMPARE(w.navigation()->survey()->remaining(), sceneViews - 1);
    QVERIFY(surveyed.wait(120000));
    QCOMPARE(surveyed.front().at(0).toInt(), sceneViews - 1);
  }

  void theSurveyWaitsWhileAnotherJobRuns() {
    MainWindow w;
    QVERIFY(gts::uitest::openInWindow(w, dataset_));
    // A long job from the start: the survey measures nothing until it ends.
    const JobPtr exporting = w.jobs()->start(JobKind::Export, "an export", true);
    QSignalSpy measured(w.navigation()->survey(), &gts::ui::ReviewSurvey::measured);
    QTest::qWait(3 * gts::ui::ReviewSurvey::kIdleMs);
    QCOMPARE(measured.count(), 0);
    QVERIFY(w.navigation()->survey()->remaining() > 0);
    QVERIFY(!w.jobs()->running(JobKind::Survey));
    w.jobs()->finish(exporting, JobState::Finished);
    QVERIFY(measured.wait(60000));
  }

  void closingTheWindowCancelsAndWaitsForItsJobs() {
    std::atomic<bool> slowWorkerReturned{false};
    const fs::path out = freshOutput("export_at_close");
    {
      MainWindow w;
      QVERIFY(gts::uitest::openInWindow(w, dataset_));
      w.exportCorrected(QString::fromStdString(out.string()), true, true, false);
      QVERIFY(w.jobs()->running(JobKind::Export));
      // A worker that takes a while to return, on the lane of long jobs.
      w.jobs()->lane(JobKind::Detect)->start([&slowWorkerReturned] {
        std::this_thread::sleep_for(std::chrono::milliseconds(300));
        slowWorkerReturned = true;
      });
    }
    // Once the window is gone no worker of it runs, and the cancelled export left nothing
    // half-written where the user asked for it.
    QVERIFY(slowWorkerReturned.load());
    QVERIFY(!fs::exists(out) || fs::is_empty(out));
  }
};

int main(int argc, char** argv) {
  QSurfaceFormat::setDefaultFormat(QVTKOpenGLNativeWidget::defaultFormat());
  QApplication app(argc, argv);
  JobsTest test;
  return QTest::qExec(&test, argc, argv);
}

#include "test_jobs.moc"
