// Sensitivity to delta: the counts at several deltas from one pass equal separate runs at each.
#include <gtest/gtest.h>

#include "gts/common/error.h"
#include "gts/visibility/sensitivity.h"
#include "visibility_fixture.h"

namespace gts {
namespace {

using test::at;

// A box at 1.5 m partly behind a labelled box at 1.0 m; over the far box, an unlabelled surface
// whose distance in front of it ramps from -5 mm to +30 mm across the columns, and a band of rows
// without depth: every delta, and the no-depth resolution, sees different pixels.
void makeRampScene(test::BoxScene& s) {
  s.addInstance(1, at(0, 0, 1.5));
  s.addInstance(2, at(-0.06, -0.06, 1.0));
  const RenderOutput r = s.renderAll();
  cv::Mat depth(480, 640, CV_32F, cv::Scalar(3.0f));
  for (int v = 0; v < 480; ++v)
    for (int u = 0; u < 640; ++u) {
      const int id = r.instanceId.at<int>(v, u);
      if (id < 0) continue;
      float z = r.depth.at<float>(v, u);
      if (id == 0) z -= static_cast<float>(-0.005 + 0.035 * (u - 300) / 40.0);
      depth.at<float>(v, u) = z;
      if (v >= 236 && v < 242) depth.at<float>(v, u) = 0.0f;
    }
  s.view.depth = depth;
}

TEST(Sensitivity, OnePassCountsEqualSeparateRunsAtEachDelta) {
  test::BoxScene s;
  makeRampScene(s);
  VisibilityOptions multi;
  multi.keepMasks = false;
  multi.sensitivityDeltas = defaultSensitivityDeltas();
  const ViewVisibility all = s.compute(multi);
  ASSERT_EQ(all.instances.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    const InstanceVisibility& iv = all.instances[i];
    ASSERT_EQ(iv.sensitivity.size(), 4u);
    for (std::size_t j = 0; j < 4; ++j) {
      VisibilityOptions single;
      single.delta = multi.sensitivityDeltas[j];
      const InstanceVisibility ref = s.compute(single).instances[i];
      EXPECT_DOUBLE_EQ(iv.sensitivity[j].delta, single.delta);
      EXPECT_EQ(iv.sensitivity[j].bopVisib, ref.bop.pxCountVisib) << i << " " << j;
      EXPECT_DOUBLE_EQ(iv.sensitivity[j].bopFraction, ref.bop.visibFract);
      EXPECT_DOUBLE_EQ(iv.sensitivity[j].occluderAwareFraction, ref.occluderAwareFraction)
          << i << " " << j;
    }
  }
  // The ramp makes the far box's counts grow with delta (else the test proves nothing), and the
  // main delta (15 mm) is the third sensitivity delta.
  const auto& far = all.instances[0];
  EXPECT_LT(far.sensitivity[0].bopVisib, far.sensitivity[1].bopVisib);
  EXPECT_LT(far.sensitivity[1].bopVisib, far.sensitivity[2].bopVisib);
  EXPECT_LT(far.sensitivity[2].bopVisib, far.sensitivity[3].bopVisib);
  EXPECT_LT(far.sensitivity[0].occluderAwareVisib, far.sensitivity[3].occluderAwareVisib);
  EXPECT_EQ(far.sensitivity[2].bopVisib, far.bop.pxCountVisib);
  EXPECT_DOUBLE_EQ(far.sensitivity[2].occluderAwareFraction, far.occluderAwareFraction);
  EXPECT_GT(far.pxNoDepth, 0);
  EXPECT_GT(far.pxOccludedByLabelled, 0);
}

TEST(Sensitivity, FractionsOfTheChosenRule) {
  test::BoxScene s;
  makeRampScene(s);
  VisibilityOptions o;
  o.sensitivityDeltas = {0.005, 0.025};
  const InstanceVisibility v = s.compute(o).instances[0];
  EXPECT_DOUBLE_EQ(fractionOf(v, VisibilityRule::Bop), v.bop.visibFract);
  EXPECT_DOUBLE_EQ(fractionOf(v, VisibilityRule::OccluderAware), v.occluderAwareFraction);
  const std::vector<double> bop = fractionsAtDeltas(v, VisibilityRule::Bop);
  ASSERT_EQ(bop.size(), 2u);
  EXPECT_DOUBLE_EQ(bop[1], v.sensitivity[1].bopFraction);
  EXPECT_DOUBLE_EQ(fractionsAtDeltas(v, VisibilityRule::OccluderAware)[0],
                   v.sensitivity[0].occluderAwareFraction);
}

TEST(Sensitivity, TooManyDeltasThrow) {
  test::BoxScene s;
  makeRampScene(s);
  VisibilityOptions o;
  o.sensitivityDeltas.assign(40, 0.01);
  EXPECT_THROW(s.compute(o), Error);
}

TEST(Sensitivity, RuleNames) {
  EXPECT_EQ(visibilityRuleFromString("bop"), VisibilityRule::Bop);
  EXPECT_EQ(visibilityRuleFromString(toString(VisibilityRule::OccluderAware)),
            VisibilityRule::OccluderAware);
  EXPECT_THROW(visibilityRuleFromString("exact"), Error);
}

}  // namespace
}  // namespace gts
