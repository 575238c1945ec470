#pragma once
// Threshold selection without tuning on the scene being scored (section VI-A of the paper): for
// each scene, the setting (a threshold, or a combination of them) with the highest F over all
// the *other* scenes is the one that scene is scored with. The total adds up each scene's counts
// under its own choice, so no scene's figures ever depend on its own labels.
#include <cstddef>
#include <vector>

#include "gts/eval/counts.h"

namespace gts {

struct LeaveOneOut {
  std::vector<int> chosen;       // per scene, the index of the setting it was scored with
  std::vector<Counts> perScene;  // per scene, its counts under that setting
  Counts total;                  // their sum
  int bestOverall = -1;          // the setting with the highest F on every scene (for reference:
  Counts bestOverallTotal;       // what tuning on the test set would report)
};

// perSetting[k][s]: the counts of scene s under setting k (every row as long as the first).
// Ties go to the lower setting index, so list settings in the order to prefer. With one scene
// there are no other scenes to choose on: it gets the setting with the highest F over nothing,
// i.e. the first. Throws gts::Error when the rows differ in length.
int bestSetting(const std::vector<std::vector<Counts>>& perSetting, int excludedScene = -1);
LeaveOneOut leaveOneOut(const std::vector<std::vector<Counts>>& perSetting);

}  // namespace gts
