#pragma once
// Compares the ground truth of two datasets scene by scene and view by view (matched by ids):
// the same instances, poses within a tolerance, the same labels and visible fractions. Used by
// `gtstudio-cli diff` and to check that conversions and exports lose nothing.
#include <string>
#include <vector>

#include "gts/common/progress.h"
#include "gts/dataset/dataset.h"

namespace gts {

struct CompareOptions {
  double translationTolerance = 1e-6;  // metres
  double rotationTolerance = 1e-6;     // radians
  double fractionTolerance = 1e-6;
  bool compareLabels = true;
};

struct CompareResult {
  int viewsCompared = 0, instancesCompared = 0;
  double maxTranslationError = 0, maxRotationError = 0, maxFractionError = 0;
  std::vector<std::string> differences;  // one sentence each; empty when equal
  bool equal() const { return differences.empty(); }
};

CompareResult compareGroundTruth(const Dataset& a, const Dataset& b, const CompareOptions& options,
                                 ProgressSink& progress);

}  // namespace gts
