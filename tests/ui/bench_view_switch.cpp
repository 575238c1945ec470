// Benchmark (CTest label bench, under Xvfb): switching to the next 640x480 view in the main
// window — load from disk, visibility render, upload to VTK, 2D overlays — until the window says
// the view is shown; walked three times: straight on, dwelling on each view, and straight on
// while the built-in detector runs on the whole dataset in the background. Target: <= 150 ms.
// Prints every figure; fails if a view fails to show or the detection does not run meanwhile.
#include <QVTKOpenGLNativeWidget.h>
#include <QAction>
#include <QApplication>
#include <QElapsedTimer>
#include <QSignalSpy>
#include <QSurfaceFormat>
#include <QTest>
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <numeric>
#include <vector>

#include "gts/common/progress.h"
#include "gts/dataset/dataset.h"
#include "gts/synth/synthesize.h"
#include "gts/ui/cloud_view.h"
#include "gts/ui/detection_controller.h"
#include "gts/ui/main_window.h"
#include "ui_test_support.h"

int main(int argc, char** argv) {
  QSurfaceFormat::setDefaultFormat(QVTKOpenGLNativeWidget::defaultFormat());
  QApplication app(argc, argv);
  const QString dir =
      gts::uitest::syntheticDataset("bench_demo", gts::SynthOptions::preset("demo"));
  // First content: from a new window to its first view shown (the dataset opened and
  // summarised, the first view read, measured and drawn). Target: <= 1.5 s.
  QElapsedTimer startup;
  startup.start();
  gts::ui::MainWindow w;
  if (!gts::uitest::openInWindow(w, dir)) return 1;
  std::printf("first content: window to first view shown %.0f ms (target <= 1500 ms)\n",
              startup.nsecsElapsed() / 1e6);
  QSignalSpy shown(&w, &gts::ui::MainWindow::viewShown);
  // Draws the 3D frame still pending, if the event loop has not drawn it already.
  auto drawPendingFrame = [&w] {
    if (w.cloudView()->renderPending()) w.cloudView()->renderNow();
  };
  const int views = int(w.dataset()->viewCount());
  // Cold switches: jumps across the tree to views never shown nor prepared (the next view is
  // built ahead, so each jump skips it), as a user clicking around the Dataset dock does.
  {
    std::vector<std::pair<int, int>> flat;
    for (int s = 0; s < int(w.dataset()->scenes().size()); ++s)
      for (int v = 0; v < int(w.dataset()->scenes()[std::size_t(s)].views.size()); ++v)
        flat.emplace_back(s, v);
    std::vector<double> coldMs, coldFrameMs;
    // Views 2, 5, 8, ...: never the first (shown) or the second (prepared while it was).
    for (int k = 2; k < views; k += 3) {
      // The user has seen the view before clicking the next one: its frame is drawn first.
      drawPendingFrame();
      QCoreApplication::processEvents();
      shown.clear();
      QElapsedTimer timer;
      timer.start();
      w.showView(flat[std::size_t(k)].first, flat[std::size_t(k)].second);
      if (!shown.wait(60000) || shown.front().at(0).toInt() != flat[std::size_t(k)].first ||
          shown.front().at(1).toInt() != flat[std::size_t(k)].second) {
        std::fprintf(stderr, "CHECK FAILED: the jump to view %d did not show it\n", k);
        return 1;
      }
      coldMs.push_back(timer.nsecsElapsed() / 1e6);
      drawPendingFrame();
      coldFrameMs.push_back(timer.nsecsElapsed() / 1e6);
    }
    for (auto* figures : {&coldMs, &coldFrameMs}) {
      std::sort(figures->begin(), figures->end());
      std::printf(
          "view switch, cold jump,        %-44s mean %6.1f  median %6.1f  p90 %6.1f  max "
          "%6.1f ms (%zu jumps)\n",
          figures == &coldMs ? "load+visibility+VTK upload+overlays:"
                             : "... + first VTK frame (software GL):",
          std::accumulate(figures->begin(), figures->end(), 0.0) / double(figures->size()),
          (*figures)[figures->size() / 2], (*figures)[figures->size() * 9 / 10], figures->back(),
          figures->size());
    }
    // Back to the first view, where the walks below start.
    shown.clear();
    w.showView(0, 0);
    if (!shown.wait(60000)) return 1;
  }
  int position = 0;  // the flat index of the view shown
  // The detector's models, for the walk during a detection.
  const QString models = QString(GTS_TEST_TMP) + "/bench_demo_models";
  {
    QSignalSpy trained(w.detection(), &gts::ui::DetectionController::modelsTrained);
    w.detection()->trainModels(models);
    if (!trained.wait(600000)) {
      std::fprintf(stderr, "training failed: %s\n", qPrintable(w.lastError()));
      return 1;
    }
  }
  // Three ways of walking: straight on (no time for the prefetch of the next view to finish),
  // dwelling 400 ms on each view, as a person looking at it does, and straight on while a
  // whole-dataset detection runs (-1).
  for (int dwell : {0, 400, -1}) {
    std::vector<double> shownMs, frameMs;
    QSignalSpy finished(w.detection(), &gts::ui::DetectionController::detectionFinished);
    if (dwell < 0) w.detection()->runDetection(gts::ui::DetectionController::Scope::Dataset);
    for (int i = 1; i < views; ++i) {
      if (dwell > 0) QTest::qWait(dwell);
      shown.clear();
      QElapsedTimer timer;
      timer.start();
      w.action("actionNextView")->trigger();
      if (!shown.wait(60000)) {
        std::fprintf(stderr, "view %d did not show\n", i);
        return 1;
      }
      shownMs.push_back(timer.nsecsElapsed() / 1e6);
      // The view shown must be the one stepped to (views in order, wrapping at the end).
      position = (position + 1) % views;
      int expectScene = 0, expectView = position;
      while (expectView >= int(w.dataset()->scenes()[expectScene].views.size()))
        expectView -= int(w.dataset()->scenes()[expectScene++].views.size());
      if (shown.front().at(0).toInt() != expectScene || shown.front().at(1).toInt() != expectView) {
        std::fprintf(stderr, "CHECK FAILED: step %d showed scene %d view %d\n", i,
                     shown.front().at(0).toInt(), shown.front().at(1).toInt());
        return 1;
      }
      drawPendingFrame();  // the first frame with the new cloud (software GL here)
      frameMs.push_back(timer.nsecsElapsed() / 1e6);
      // Only switches made while the detection ran count for that walk: on a quick machine it
      // may end first.
      if (dwell < 0 && !finished.isEmpty()) {
        shownMs.pop_back();
        frameMs.pop_back();
        break;
      }
    }
    if (dwell < 0) {
      if (shownMs.size() < 8) {
        std::fprintf(stderr,
                     "CHECK FAILED: only %zu switches were made while the detection ran "
                     "(it ended %s): too few to measure\n",
                     shownMs.size(), finished.isEmpty() ? "later" : "first");
        return 1;
      }
      std::printf("switches while detecting: %zu of %d\n", shownMs.size(), views - 1);
      QElapsedTimer detecting;
      detecting.start();
      if ((finished.isEmpty() && !finished.wait(600000)) ||
          finished.front().at(0).toInt() != views) {
        std::fprintf(stderr, "CHECK FAILED: the detection did not finish on every view: %s\n",
                     qPrintable(w.lastError()));
        return 1;
      }
      std::printf("whole-dataset detection went on %.1f s after the walk (%d views)\n",
                  detecting.nsecsElapsed() / 1e9, views);
    }
    for (auto* figures : {&shownMs, &frameMs}) {
      std::vector<double> sorted = *figures;
      std::sort(sorted.begin(), sorted.end());
      const double mean = std::accumulate(sorted.begin(), sorted.end(), 0.0) / sorted.size();
      std::printf("view switch, %-18s %-44s mean %6.1f  median %6.1f  p90 %6.1f  max %6.1f ms\n",
                  dwell < 0    ? "while detecting,"
                  : dwell == 0 ? "dwell 0 ms,"
                               : "dwell 400 ms,",
                  figures == &shownMs ? "load+visibility+VTK upload+overlays:"
                                      : "... + first VTK frame (software GL):",
                  mean, sorted[sorted.size() / 2], sorted[sorted.size() * 9 / 10], sorted.back());
    }
  }
  std::printf("target: <= 150 ms per switch (640x480, %d views)\n", views - 1);
  return 0;
}
