#pragma once
// How the 3D and the 2D view share the central area: side by side or one above the other,
// whichever shows the image larger (the 2D view keeps the image's aspect, so a tall narrow half
// letterboxes it: at 1600 x 1000 with the docks open, side by side left the image a third of its
// view). The 3D view takes any shape.
#include <QSize>
#include <Qt>
#include <algorithm>

namespace gts::ui {

inline Qt::Orientation bestSplit(QSize area, QSize image) {
  if (area.isEmpty() || image.isEmpty()) return Qt::Horizontal;
  auto scale = [&](double w, double h) { return std::min(w / image.width(), h / image.height()); };
  const double sideBySide = scale(area.width() / 2.0, area.height());
  const double stacked = scale(area.width(), area.height() / 2.0);
  return stacked > sideBySide * 1.05 ? Qt::Vertical : Qt::Horizontal;  // 5 %: no flapping
}

}  // namespace gts::ui
