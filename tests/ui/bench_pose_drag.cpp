// Benchmark (CTest label bench, under Xvfb): the live update while a user drags a pose with the
// gizmo - for each mouse move, the view's visibility, residual and matches are rebuilt for the
// dragged pose and the 2D view and Properties dock show them. Target: >= 30 updates per second
// on a 640x480 view. Drives real mouse events on the 3D view's translate handle, so the VTK
// frame of the moving mesh is included. Prints its figures; fails only if the drag does nothing.
#include <QVTKOpenGLNativeWidget.h>
#include <QApplication>
#include <QElapsedTimer>
#include <QMouseEvent>
#include <QSignalSpy>
#include <QSurfaceFormat>
#include <QTest>
#include <QUndoStack>
#include <cstdio>
#include <filesystem>

#include "gts/common/progress.h"
#include "gts/dataset/dataset.h"
#include "gts/synth/synthesize.h"
#include "gts/ui/cloud_view.h"
#include "gts/ui/main_window.h"
#include "gts/ui/view_bundle.h"
#include "ui_test_support.h"

using gts::uitest::sendMouse;

int main(int argc, char** argv) {
  QSurfaceFormat::setDefaultFormat(QVTKOpenGLNativeWidget::defaultFormat());
  QApplication app(argc, argv);
  const QString dir =
      gts::uitest::syntheticDataset("bench_drag_demo", gts::SynthOptions::preset("demo"));
  gts::ui::MainWindow w;
  if (!gts::uitest::openInWindow(w, dir)) return 1;
  const auto bundle = w.currentBundle();
  int target = -1;
  for (std::size_t i = 0; i < bundle->meshes.size() && target < 0; ++i)
    if (bundle->meshes[i]) target = int(i);
  w.selectInstance(target);
  gts::ui::CloudView* view = w.cloudView();
  const QPointF from = view->gizmoHandlePosition(gts::ui::CloudView::GizmoHandle::TranslateX);
  if (from.x() < 0) {
    std::fprintf(stderr, "no gizmo handle to drag\n");
    return 1;
  }
  const auto& k = bundle->view->intrinsics;
  std::printf("view %dx%d, %zu instances, dragging instance %d\n", k.width, k.height,
              bundle->view->instances.size(), target);

  // A drag of 120 mouse moves, each handed to the event loop as a person's moves are: the window
  // builds one preview per turn of the loop with the newest pose.
  const int moves = 120;
  const int before = w.livePreviewCount();
  const int editsBefore = w.undoStack()->count();
  const double busyBefore = w.livePreviewSeconds();
  sendMouse(view, QEvent::MouseButtonPress, from.toPoint(), Qt::LeftButton);
  QElapsedTimer timer;
  timer.start();
  for (int i = 1; i <= moves; ++i) {
    const double dx = 60.0 * std::sin(i * 0.1);
    sendMouse(view, QEvent::MouseMove, (from + QPointF(dx, 0)).toPoint(), Qt::LeftButton);
    QApplication::processEvents();
  }
  const double seconds = timer.nsecsElapsed() / 1e9;
  sendMouse(view, QEvent::MouseButtonRelease, from.toPoint(), Qt::NoButton);
  const int previews = w.livePreviewCount() - before;
  const double busy = w.livePreviewSeconds() - busyBefore;
  // The update itself: visibility and residual of the dragged pose, matches, 2D overlays and
  // the Properties dock - what decides the rate on a machine whose GPU draws the 3D view.
  std::printf(
      "live update (visibility + residual + overlays): %.1f ms each = %.1f updates/s "
      "(target >= 30/s)\n",
      1000.0 * busy / previews, previews / busy);
  // Everything, with the 3D view's frame of the moving mesh; under Xvfb that frame is drawn by
  // software OpenGL, which dominates.
  std::printf("whole drag loop incl. 3D frame: %d moves, %d updates in %.3f s = %.1f updates/s\n",
              moves, previews, seconds, previews / seconds);
  // The output must be right too: live previews were built, and the release made one edit.
  const bool ok = previews > 0 && w.undoStack()->count() == editsBefore + 1;
  if (!ok)
    std::fprintf(stderr, "CHECK FAILED: %d previews, %d edits from the drag\n", previews,
                 w.undoStack()->count() - editsBefore);
  return ok ? 0 : 1;
}
