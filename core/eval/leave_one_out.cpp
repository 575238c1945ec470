#include "gts/eval/leave_one_out.h"

#include <string>

#include "gts/common/error.h"

namespace gts {

int bestSetting(const std::vector<std::vector<Counts>>& perSetting, int excludedScene) {
  int best = -1;
  double bestF = -1;
  for (std::size_t k = 0; k < perSetting.size(); ++k) {
    if (perSetting[k].size() != perSetting.front().size())
      throw Error("threshold selection: setting " + std::to_string(k) + " has counts for " +
                  std::to_string(perSetting[k].size()) + " scenes, setting 0 for " +
                  std::to_string(perSetting.front().size()));
    Counts sum;
    for (std::size_t s = 0; s < perSetting[k].size(); ++s)
      if (int(s) != excludedScene) sum += perSetting[k][s];
    const double f = sum.f1();
    if (f > bestF) {
      bestF = f;
      best = int(k);
    }
  }
  return best;
}

LeaveOneOut leaveOneOut(const std::vector<std::vector<Counts>>& perSetting) {
  LeaveOneOut r;
  if (perSetting.empty()) return r;
  r.bestOverall = bestSetting(perSetting);
  for (const Counts& c : perSetting[std::size_t(r.bestOverall)])
    r.bestOverallTotal += c;
  const std::size_t scenes = perSetting.front().size();
  for (std::size_t s = 0; s < scenes; ++s) {
    const int k = scenes > 1 ? bestSetting(perSetting, int(s)) : 0;
    r.chosen.push_back(k);
    r.perScene.push_back(perSetting[std::size_t(k)][s]);
    r.total += r.perScene.back();
  }
  return r;
}

}  // namespace gts
