#include "gts/ui/object_palette.h"

#include <cmath>

namespace gts::ui {

QColor objectColor(int objectId) {
  // Golden-angle hue steps keep neighbouring ids far apart on the colour wheel. Greens (90-150
  // degrees) are left out so that no object looks like a true positive.
  double hue = std::fmod(objectId * 137.50776405, 300.0);
  if (hue >= 90.0) hue += 60.0;
  const int value = objectId % 2 == 0 ? 235 : 200;
  return QColor::fromHsv(static_cast<int>(hue), 190, value);
}

QColor truePositiveColor() {
  return QColor(60, 200, 90);
}
QColor falsePositiveColor() {
  return QColor(235, 60, 50);
}
QColor missedColor() {
  return QColor(255, 170, 0);
}

}  // namespace gts::ui
