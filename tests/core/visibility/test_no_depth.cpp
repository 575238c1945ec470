// The occluder-aware rule's pixels without observed depth: resolved from the observations
// around them, and left visible where the model's own steep surface explains the missing depth.
#include <gtest/gtest.h>

#include <cmath>

#include "visibility_fixture.h"

namespace gts {
namespace {

using test::at;

int countWhere(const cv::Mat& ids, int id) {
  return cv::countNonZero(ids == id);
}

TEST(NoDepth, BandWithoutDepthBehindAnUnlabelledOccluderIsOccluded) {
  test::BoxScene s;
  s.addInstance(1, at(0, 0, 1.5));
  // An unlabelled wall at 1.3 m hides the box, and loses its depth in a 10-pixel column band
  // through the middle of the box (as a sensor does on a steep or dark strip).
  s.view.depth = cv::Mat(480, 640, CV_32F, cv::Scalar(1.3f));
  s.view.depth.colRange(315, 325).setTo(0.0f);
  const InstanceVisibility v = s.compute().instances[0];
  EXPECT_GT(v.bop.visibFract, 0.2) << "BOP counts the band visible";
  EXPECT_EQ(v.pxNoDepthOccluded, v.pxNoDepth);
  EXPECT_DOUBLE_EQ(v.occluderAwareFraction, 0.0);
  // Without the resolution the band counts visible, as in BOP.
  VisibilityOptions off;
  off.fillRadius = 0;
  EXPECT_DOUBLE_EQ(s.compute(off).instances[0].occluderAwareFraction, v.bop.visibFract);
  // A band wider than the search reach keeps its middle visible: no evidence there.
  VisibilityOptions shortReach;
  shortReach.fillRadius = 2;
  const double f = s.compute(shortReach).instances[0].occluderAwareFraction;
  EXPECT_GT(f, 0.0);
  EXPECT_LT(f, v.bop.visibFract);
}

TEST(NoDepth, DropoutsOnAVisibleObjectStayVisible) {
  test::BoxScene s;
  s.addInstance(1, at(0.02, -0.01, 1.2));
  s.view.depth = s.renderAll().depth.clone();
  s.view.depth.setTo(2.5f, s.view.depth == 0);  // a wall far behind
  cv::RNG rng(7);
  for (int k = 0; k < 4000; ++k)
    s.view.depth.at<float>(rng.uniform(200, 280), rng.uniform(280, 360)) = 0.0f;
  const InstanceVisibility v = s.compute().instances[0];
  EXPECT_GT(v.pxNoDepth, 100);
  EXPECT_EQ(v.pxNoDepthOccluded, 0);
  EXPECT_DOUBLE_EQ(v.occluderAwareFraction, 1.0);
}

TEST(NoDepth, ALabelledOccluderNextToTheHoleDoesNotCountAsEvidence) {
  test::BoxScene s;
  s.addInstance(1, at(0, 0, 1.5));
  s.addInstance(2, at(-0.05, 0, 1.0));  // labelled, covers the far box's left part
  const RenderOutput r = s.renderAll();
  s.view.depth = r.depth.clone();
  // The sensor loses 4 pixels of the far box along the near box's edge.
  for (int v = 0; v < 480; ++v)
    for (int u = 1; u < 640; ++u)
      if (r.instanceId.at<int>(v, u) == 0 && r.instanceId.at<int>(v, u - 1) == 1)
        s.view.depth(cv::Rect(u, v, 4, 1)).setTo(0.0f);
  const InstanceVisibility v = s.compute().instances[0];
  EXPECT_GT(v.pxNoDepth, 40);
  EXPECT_EQ(v.pxNoDepthOccluded, 0);
  EXPECT_DOUBLE_EQ(v.occluderAwareFraction, double(countWhere(r.instanceId, 0)) / v.bop.pxCountAll);
}

TEST(NoDepth, MissingDepthOnTheModelsOwnSteepFaceIsExplained) {
  test::BoxScene s;
  // Turned 80 degrees about the vertical: one face is seen at a grazing angle, one nearly
  // face-on.
  Eigen::Isometry3d pose = at(0, 0, 1.5);
  pose.rotate(Eigen::AngleAxisd(80 * M_PI / 180, Eigen::Vector3d::UnitY()));
  s.addInstance(1, pose);
  const RenderOutput r = s.renderAll();
  const CameraIntrinsics& k = s.view.intrinsics;
  // The sensor sees the steep face as nothing, and an unlabelled surface 20 cm in front of the
  // rest of the box; behind the box, nothing in range.
  s.view.depth = cv::Mat::zeros(480, 640, CV_32F);
  int steep = 0;
  for (int v = 0; v < 480; ++v)
    for (int u = 0; u < 640; ++u) {
      if (r.instanceId.at<int>(v, u) != 0) continue;
      const cv::Vec3f n = r.normals.at<cv::Vec3f>(v, u);
      const Eigen::Vector3f ray((u - k.cx) / k.fx, (v - k.cy) / k.fy, 1.0f);
      const float cosAngle = std::fabs(Eigen::Vector3f(n[0], n[1], n[2]).dot(ray)) / ray.norm();
      if (cosAngle < std::cos(75 * M_PI / 180)) {
        ++steep;
      } else {
        s.view.depth.at<float>(v, u) = r.depth.at<float>(v, u) - 0.2f;
      }
    }
  ASSERT_GT(steep, 50);
  const InstanceVisibility v = s.compute().instances[0];
  EXPECT_DOUBLE_EQ(v.occluderAwareFraction, double(steep) / v.bop.pxCountAll);
  // Without that explanation, the occluder beside the strip wins.
  VisibilityOptions noExplanation;
  noExplanation.grazingDeg = 90;  // nothing is steeper than 90 degrees
  EXPECT_LT(s.compute(noExplanation).instances[0].occluderAwareFraction,
            0.5 * double(steep) / v.bop.pxCountAll);
}

TEST(NoDepth, TheProjectorsShadowLeftOfANearerSurfaceIsVisible) {
  test::BoxScene s;
  s.addInstance(1, at(0, 0, 1.5));
  const RenderOutput r = s.renderAll();
  s.view.depth = r.depth.clone();
  s.view.depth.setTo(2.5f, s.view.depth == 0);  // a wall far behind
  // An unlabelled surface at 1.0 m covers everything from column 312 on, all of the box but its
  // 10 leftmost columns (the box spans about 302-337). A Kinect's projector, 7.5 cm to the
  // right, cannot light those 10 columns (its shadow there could be 12 wide): the camera sees
  // the box there without depth, and around them only the nearer surface votes (hidden).
  const int edge = 312;
  s.view.depth.colRange(edge, 640).setTo(1.0f);
  s.view.depth.colRange(edge - 10, edge).setTo(0.0f);
  // A hole inside the nearer surface: not a shadow (nearer on both sides), so it stays hidden.
  s.view.depth.colRange(edge + 5, edge + 9).setTo(0.0f);
  int trulyVisible = 0;
  for (int v = 0; v < 480; ++v)
    for (int u = 0; u < edge; ++u)
      trulyVisible += r.instanceId.at<int>(v, u) == 0;
  const InstanceVisibility v = s.compute().instances[0];
  const int rows = v.bop.bboxObj[3];
  EXPECT_GE(v.pxNoDepthShadow, 9 * rows) << "columns 2-10 left of the edge";
  EXPECT_LT(v.pxNoDepthShadow, 10 * rows + 1);
  EXPECT_GE(v.pxNoDepthOccluded, 4 * rows) << "the hole in the nearer surface";
  // All but the rim column next to the edge (left to the votes) counts visible.
  EXPECT_NEAR(v.occluderAwareFraction * v.bop.pxCountAll, trulyVisible, rows + 1);
  // Without a projector model the shadow is voted hidden by the nearer surface beside it: the
  // box would count fully occluded.
  VisibilityOptions noProjector;
  noProjector.projectorBaseline = 0;
  const InstanceVisibility w = s.compute(noProjector).instances[0];
  EXPECT_EQ(w.pxNoDepthShadow, 0);
  EXPECT_LT(w.occluderAwareFraction, v.occluderAwareFraction - 5.0 * rows / v.bop.pxCountAll);
}

}  // namespace
}  // namespace gts
