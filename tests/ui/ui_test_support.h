#pragma once
// Shared by the GUI tests and benchmarks: the generated dataset they open. Each binary names its
// own folder, so tests that CTest runs in parallel never generate into the same one.
#include <QApplication>
#include <QMouseEvent>
#include <QSignalSpy>
#include <QString>
#include <QTest>
#include <cstdio>
#include <filesystem>

#include "gts/common/progress.h"
#include "gts/synth/synthesize.h"
#include "gts/ui/main_window.h"

namespace gts::uitest {

// GTS_TEST_TMP/<name>, generated with `options` on first use (a complete dataset has its
// sidecar, which the writer writes last).
inline QString syntheticDataset(const char* name, gts::SynthOptions options) {
  const std::filesystem::path dir = std::filesystem::path(GTS_TEST_TMP) / name;
  if (!std::filesystem::exists(dir / "gtstudio_dataset.json")) {
    std::filesystem::create_directories(GTS_TEST_TMP);
    gts::NullProgress quiet;
    options.force = true;
    gts::synthesizeDataset(options, dir, quiet);
  }
  return QString::fromStdString(dir.string());
}

// Shows `w` at 1600x1000 as the active window without error dialogs, opens `dataset` and waits
// for its first view; false (with a message on stderr) when it does not show within a minute.
inline bool openInWindow(gts::ui::MainWindow& w, const QString& dataset) {
  w.setErrorDialogsEnabled(false);
  w.resize(1600, 1000);
  w.show();
  if (!QTest::qWaitForWindowExposed(&w)) return false;
  QApplication::setActiveWindow(&w);  // so that the window's shortcuts take key clicks
  QSignalSpy shown(&w, &gts::ui::MainWindow::viewShown);
  w.openDataset(dataset);
  if (shown.wait(60000)) return true;
  std::fprintf(stderr, "the first view of %s did not show: %s\n", qPrintable(dataset),
               qPrintable(w.lastError()));
  return false;
}

// A mouse event sent straight to `w` (the button that changed is the left one), as a drag or a
// click on a real widget gets it.
inline void sendMouse(QWidget* w, QEvent::Type type, QPoint pos, Qt::MouseButtons buttons,
                      Qt::KeyboardModifiers modifiers = Qt::NoModifier) {
  QMouseEvent e(type, pos, w->mapToGlobal(pos), Qt::LeftButton, buttons, modifiers);
  QApplication::sendEvent(w, &e);
}

}  // namespace gts::uitest
