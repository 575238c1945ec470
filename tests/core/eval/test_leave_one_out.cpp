// Leave-one-out threshold selection: each scene is scored with the setting that is best on the
// other scenes, never with the one its own labels would pick.
#include <gtest/gtest.h>

#include "gts/common/error.h"
#include "gts/eval/leave_one_out.h"

namespace gts {
namespace {

Counts counts(int tp, int fp, int fn) {
  Counts c;
  c.truePositives = tp;
  c.falsePositives = fp;
  c.falseNegatives = fn;
  return c;
}

TEST(LeaveOneOut, TheHeldOutSceneIsScoredWithTheOtherScenesChoice) {
  // Setting 0 is perfect on scene 2 and poor elsewhere; setting 1 is good on scenes 0 and 1 and
  // bad on scene 2. Scene 2 must get setting 1 - a selection that looked at scene 2 itself would
  // give it setting 0 and a perfect score.
  const std::vector<std::vector<Counts>> perSetting = {
      {counts(2, 8, 8), counts(2, 8, 8), counts(50, 0, 0)},
      {counts(9, 1, 1), counts(9, 1, 1), counts(10, 20, 40)},
  };
  const LeaveOneOut r = leaveOneOut(perSetting);
  ASSERT_EQ(r.chosen.size(), 3u);
  EXPECT_EQ(r.chosen[2], 1);
  EXPECT_EQ(r.perScene[2], counts(10, 20, 40));
  // Scenes 0 and 1: on the others (one of them plus scene 2), setting 0 has 52 TP, 8 FP, 8 FN
  // (F 0.897) and setting 1 19, 21, 41 (F 0.38): each gets setting 0.
  EXPECT_EQ(r.chosen[0], 0);
  EXPECT_EQ(r.chosen[1], 0);
  EXPECT_EQ(r.total, counts(2, 8, 8) + counts(2, 8, 8) + counts(10, 20, 40));
  // Tuned on all scenes at once, setting 0 wins (54/16/16 against 28/22/42) - and scores higher
  // than leave-one-out, as the paper warns.
  EXPECT_EQ(r.bestOverall, 0);
  EXPECT_GT(r.bestOverallTotal.f1(), r.total.f1());
}

TEST(LeaveOneOut, ChangingOnlyTheHeldOutSceneNeverChangesItsChoice) {
  std::vector<std::vector<Counts>> perSetting = {
      {counts(5, 1, 1), counts(5, 1, 1), counts(5, 1, 1), counts(1, 0, 9)},
      {counts(4, 3, 2), counts(4, 3, 2), counts(4, 3, 2), counts(9, 0, 1)},
  };
  const int before = leaveOneOut(perSetting).chosen[3];
  // Make scene 3 overwhelmingly prefer the other setting: its own choice must not move.
  perSetting[0][3] = counts(100, 0, 0);
  perSetting[1][3] = counts(0, 100, 100);
  EXPECT_EQ(leaveOneOut(perSetting).chosen[3], before);
  EXPECT_EQ(bestSetting(perSetting, 3), before);
}

TEST(LeaveOneOut, TiesGoToTheFirstSettingAndBadTablesAreRefused) {
  const std::vector<std::vector<Counts>> same = {{counts(1, 1, 1), counts(1, 1, 1)},
                                                 {counts(1, 1, 1), counts(1, 1, 1)}};
  EXPECT_EQ(leaveOneOut(same).chosen, (std::vector<int>{0, 0}));
  EXPECT_TRUE(leaveOneOut({}).chosen.empty());
  // One scene: nothing to choose on; it gets the first setting.
  EXPECT_EQ(leaveOneOut({{counts(0, 5, 5)}, {counts(5, 0, 0)}}).chosen, (std::vector<int>{0}));
  EXPECT_THROW(leaveOneOut({{counts(1, 0, 0)}, {counts(1, 0, 0), counts(1, 0, 0)}}), Error);
}

}  // namespace
}  // namespace gts
