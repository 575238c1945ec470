// Benchmark (CTest label bench, under Xvfb): switching to the next 640x480 view in the main
// window — load from disk, visibility render, upload to VTK, 2D overlays — until the window says
// the view is shown. Target: <= 150 ms. Prints every figure; fails only if a view fails to show.
#include <QAction>
#include <QApplication>
#include <QElapsedTimer>
#include <QSignalSpy>
#include <QSurfaceFormat>
#include <QVTKOpenGLNativeWidget.h>
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <numeric>
#include <vector>

#include "gts/common/progress.h"
#include "gts/dataset/dataset.h"
#include "gts/synth/synthesize.h"
#include "gts/ui/cloud_view.h"
#include "gts/ui/main_window.h"

namespace fs = std::filesystem;

int main(int argc, char** argv) {
  QSurfaceFormat::setDefaultFormat(QVTKOpenGLNativeWidget::defaultFormat());
  QApplication app(argc, argv);
  const fs::path dir = fs::path(GTS_TEST_TMP) / "bench_demo";
  if (!fs::exists(dir / "gtstudio_dataset.json")) {
    gts::NullProgress quiet;
    gts::SynthOptions o = gts::SynthOptions::preset("demo");
    o.force = true;
    gts::synthesizeDataset(o, dir, quiet);
  }
  gts::ui::MainWindow w;
  w.setErrorDialogsEnabled(false);
  w.resize(1600, 1000);
  w.show();
  QSignalSpy shown(&w, &gts::ui::MainWindow::viewShown);
  w.openDataset(QString::fromStdString(dir.string()));
  if (!shown.wait(60000)) {
    std::fprintf(stderr, "the first view did not show\n");
    return 1;
  }
  const int views = int(w.dataset()->viewCount());
  std::vector<double> ms;
  for (int i = 1; i < views; ++i) {
    shown.clear();
    QElapsedTimer timer;
    timer.start();
    w.action("actionNextView")->trigger();
    if (!shown.wait(60000)) {
      std::fprintf(stderr, "view %d did not show\n", i);
      return 1;
    }
    w.cloudView()->renderNow();  // count the first frame with the new cloud too
    ms.push_back(timer.nsecsElapsed() / 1e6);
  }
  std::vector<double> sorted = ms;
  std::sort(sorted.begin(), sorted.end());
  const double mean = std::accumulate(ms.begin(), ms.end(), 0.0) / ms.size();
  std::printf("view switch (640x480, %d views, load + visibility + VTK upload + overlays + first "
              "frame):\n  mean %.1f ms  median %.1f ms  p90 %.1f ms  max %.1f ms  (target <= 150 ms)\n",
              int(ms.size()), mean, sorted[sorted.size() / 2], sorted[sorted.size() * 9 / 10],
              sorted.back());
  return 0;
}
