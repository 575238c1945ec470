#pragma once
// Numbers as the user reads them: in the user's locale, the way Qt's number boxes show them, so
// that a German desktop sees "97,5 %" in the tables and "12,50" in the pose fields alike.
// (QString::number and QString::arg(double) always use a decimal point.) Numbers written to
// files never go through here: the core writes those locale-independently.
#include <QLocale>
#include <QString>

namespace gts::ui {

// `v` with `decimals` digits after the separator, e.g. decimalText(0.5, 2) = "0,50" in German.
inline QString decimalText(double v, int decimals) {
  return QLocale().toString(v, 'f', decimals);
}
// `v` with `significant` digits, e.g. generalText(0.123456, 4) = "0,1235" in German.
inline QString generalText(double v, int significant) {
  return QLocale().toString(v, 'g', significant);
}
// A fraction in [0, 1] as a percentage, e.g. percentText(0.975) = "97,5 %" in German.
inline QString percentText(double fraction, int decimals = 1) {
  return decimalText(fraction * 100.0, decimals) + QStringLiteral(" %");
}

}  // namespace gts::ui
