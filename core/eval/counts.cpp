#include "gts/eval/counts.h"

namespace gts {

double Counts::precision() const {
  const int declared = truePositives + falsePositives;
  return declared == 0 ? 1.0 : static_cast<double>(truePositives) / declared;
}

double Counts::recall() const {
  const int present = truePositives + falseNegatives;
  return present == 0 ? 1.0 : static_cast<double>(truePositives) / present;
}

double Counts::f1() const {
  const int denominator = 2 * truePositives + falsePositives + falseNegatives;
  return denominator == 0 ? 1.0 : 2.0 * truePositives / denominator;
}

Counts& Counts::operator+=(const Counts& o) {
  truePositives += o.truePositives;
  falsePositives += o.falsePositives;
  falseNegatives += o.falseNegatives;
  ignored += o.ignored;
  notDeclared += o.notDeclared;
  onImposters += o.onImposters;
  return *this;
}

bool operator==(const Counts& a, const Counts& b) {
  return a.truePositives == b.truePositives && a.falsePositives == b.falsePositives &&
         a.falseNegatives == b.falseNegatives && a.ignored == b.ignored &&
         a.notDeclared == b.notDeclared && a.onImposters == b.onImposters;
}

}  // namespace gts
