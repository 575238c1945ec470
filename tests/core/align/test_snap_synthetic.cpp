// Snap on the generator's cluttered tabletop views (small preset, rendered in memory with its
// Kinect-like sensor model): every well-visible ground-truth instance, moved 15 mm and turned
// 5 degrees, must come back within the 5 mm / 2 degrees. Cans and bottles are
// symmetric about their axis, so only their axis direction counts for them.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "align_scene.h"
#include "gts/align/icp_snap.h"
#include "gts/synth/generator.h"

namespace gts {
namespace {

using namespace gts::synth;

TEST(IcpSnapSynthetic, SnapsVisibleInstancesOfClutteredViews) {
  SynthContext ctx(SynthOptions::small());
  std::map<int, const ObjectSpec*> specOf;
  for (const ObjectSpec& o : ctx.catalogue())
    specOf[o.id] = &o;

  int tried = 0;
  const Eigen::Vector3d shifts[] = {{1, 0.5, -0.3}, {-0.4, 1, 0.6}, {0.2, -0.7, 1}};
  const Eigen::Vector3d axes[] = {{0.2, 1, 0.3}, {1, -0.3, 0.5}, {-0.5, 0.4, 1}};
  for (int scene = 0; scene < ctx.options().scenes; ++scene) {
    const SceneLayout layout = layoutScene(ctx.options(), ctx.catalogue(), scene);
    const View view = ctx.testView(layout, ctx.sceneItems(layout), 0);
    for (std::size_t i = 0; i < view.instances.size(); ++i) {
      const GtInstance& g = view.instances[i];
      if (!g.visibleFraction || *g.visibleFraction < 0.5) continue;
      const ObjectSpec& spec = *specOf.at(g.objectId);
      const int k = tried % 3;
      const Eigen::Isometry3d start =
          aligntest::perturb(g.pose, 0.015 * shifts[k].normalized(), axes[k], 5.0);
      const SnapResult r = snapPose(view.cloud, *spec.mesh, start);
      ++tried;
      const auto e = aligntest::poseError(r.pose, g.pose);
      // The model's z axis is a lathe object's axis of symmetry.
      const double axisDeg =
          std::acos(std::min(1.0, (r.pose.linear().col(2)).dot(g.pose.linear().col(2)))) * 180 /
          aligntest::kPi;
      SCOPED_TRACE("scene " + std::to_string(scene) + " instance " + std::to_string(i) + " (" +
                   spec.name + "): " + std::to_string(e.translation * 1000) + " mm, " +
                   std::to_string(e.rotationDeg) + " deg, axis " + std::to_string(axisDeg) +
                   " deg; " + r.message);
      EXPECT_TRUE(r.converged);
      EXPECT_LT(e.translation, 0.005);
      EXPECT_LT(spec.isLathe() ? axisDeg : e.rotationDeg, 2.0);
      EXPECT_LT(r.residualAfter, r.residualBefore);
    }
  }
  EXPECT_GE(tried, 8) << "the small preset should show several well-visible instances";
}

TEST(IcpSnapImproves, AWorseFitIsNoImprovement) {
  SnapResult r;
  r.inliersBefore = r.inliersAfter = 900;
  r.residualBefore = 0.00166;
  r.residualAfter = 0.00167;  // what a second snap once applied: 1.66 -> 1.67 mm
  EXPECT_FALSE(improves(r));
  std::swap(r.residualBefore, r.residualAfter);
  EXPECT_TRUE(improves(r));
  r.inliersAfter = 800;  // lower residual on a good deal less support
  EXPECT_FALSE(improves(r));
  r.inliersBefore = 300;  // back onto the surface: much more support, residual a little higher
  r.inliersAfter = 900;
  r.residualBefore = 0.0015;
  r.residualAfter = 0.0018;
  EXPECT_TRUE(improves(r));
  r.inliersAfter = 0;
  EXPECT_FALSE(improves(r));
}

TEST(IcpSnapImproves, TheFirstSnapImprovesAndASecondOneNeverMakesTheFitWorse) {
  SynthContext ctx(SynthOptions::small());
  std::map<int, const ObjectSpec*> specOf;
  for (const ObjectSpec& o : ctx.catalogue())
    specOf[o.id] = &o;
  const SceneLayout layout = layoutScene(ctx.options(), ctx.catalogue(), 0);
  const View view = ctx.testView(layout, ctx.sceneItems(layout), 0);
  int tried = 0;
  for (const GtInstance& g : view.instances) {
    if (!g.visibleFraction || *g.visibleFraction < 0.5) continue;
    const Mesh& mesh = *specOf.at(g.objectId)->mesh;
    const SnapResult first =
        snapPose(view.cloud, mesh,
                 aligntest::perturb(g.pose, Eigen::Vector3d(0.01, -0.008, 0.008),
                                    Eigen::Vector3d(1, 2, 0.5), 5.0));
    EXPECT_TRUE(improves(first)) << first.message;
    const SnapResult second = snapPose(view.cloud, mesh, first.pose);
    // Applied only when it improves; then it is no worse by both measures' margins.
    if (improves(second)) {
      EXPECT_TRUE(second.inliersAfter >= 1.05 * second.inliersBefore ||
                  second.residualAfter < second.residualBefore);
    }
    ++tried;
  }
  EXPECT_GE(tried, 2);
}

}  // namespace
}  // namespace gts
