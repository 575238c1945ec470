// Visibility from rendering vs observed depth, on analytic scenes built with the real renderer.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include "gts/common/error.h"
#include "gts/render/primitives.h"
#include "gts/visibility/visibility.h"

namespace gts {
namespace {

Eigen::Isometry3d at(double x, double y, double z) {
  Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
  p.translation() = Eigen::Vector3d(x, y, z);
  return p;
}

struct Fixture {
  Renderer renderer;
  int box = renderer.addMesh(std::make_shared<Mesh>(makeBox(0.1f, 0.1f, 0.1f)));
  int big = renderer.addMesh(std::make_shared<Mesh>(makeBox(0.3f, 0.3f, 0.05f)));
  View view;
  Fixture() { view.intrinsics = CameraIntrinsics{}; }
  void addInstance(int objectId, const Eigen::Isometry3d& pose) {
    GtInstance g;
    g.objectId = objectId;
    g.pose = pose;
    view.instances.push_back(g);
  }
  // Observed depth = what the sensor would see of the listed instances (noise-free).
  void observe(const std::vector<RenderInstance>& scene) {
    view.depth = renderer.render(view.intrinsics, scene).depth;
  }
};

TEST(Visibility, UnoccludedIsOneAndHiddenBehindLabelledIsZero) {
  Fixture f;
  f.addInstance(1, at(0, 0, 1.0));  // front, big
  f.addInstance(2, at(0, 0, 1.5));  // small, right behind it
  f.observe({{f.big, at(0, 0, 1.0)}, {f.box, at(0, 0, 1.5)}});
  const auto vis = computeVisibility(f.renderer, f.view, {f.big, f.box});
  ASSERT_EQ(vis.instances.size(), 2u);
  EXPECT_DOUBLE_EQ(vis.instances[0].bop.visibFract, 1.0);
  EXPECT_DOUBLE_EQ(vis.instances[0].occluderAwareFraction, 1.0);
  EXPECT_EQ(vis.instances[1].bop.pxCountVisib, 0);
  EXPECT_DOUBLE_EQ(vis.instances[1].bop.visibFract, 0.0);
  EXPECT_GT(vis.instances[1].bop.pxCountAll, 1000);
  EXPECT_EQ(vis.instances[1].pxOccludedByLabelled, vis.instances[1].bop.pxCountAll);
  EXPECT_EQ(vis.instances[1].bop.bboxVisib, Eigen::Vector4i(-1, -1, -1, -1));
}

TEST(Visibility, MissingDepthCountsVisibleForBopButLabelledOccluderStillOccludes) {
  Fixture f;
  f.addInstance(1, at(0, 0, 1.0));
  f.addInstance(2, at(0, 0, 1.5));
  f.view.depth = cv::Mat::zeros(480, 640, CV_32F);  // the sensor saw nothing at all
  const auto vis = computeVisibility(f.renderer, f.view, {f.big, f.box});
  EXPECT_DOUBLE_EQ(vis.instances[1].bop.visibFract, 1.0) << "BOP: no depth = visible";
  EXPECT_DOUBLE_EQ(vis.instances[1].occluderAwareFraction, 0.0);
  EXPECT_EQ(vis.instances[0].pxNoDepth, vis.instances[0].bop.pxCountAll);
  EXPECT_EQ(vis.instances[0].bop.pxCountValid, 0);
}

TEST(Visibility, UnlabelledOccluderAndDeltaThreshold) {
  Fixture f;
  f.addInstance(2, at(0, 0, 1.5));
  // An unlabelled plane 10 mm in front of the box's front face (at 1.45 m) covers it.
  f.view.depth = cv::Mat(480, 640, CV_32F, cv::Scalar(1.44f));
  auto vis = computeVisibility(f.renderer, f.view, {f.box});
  EXPECT_DOUBLE_EQ(vis.instances[0].bop.visibFract, 1.0) << "10 mm < delta 15 mm";
  VisibilityOptions tight;
  tight.delta = 0.005;
  vis = computeVisibility(f.renderer, f.view, {f.box}, tight);
  EXPECT_EQ(vis.instances[0].bop.pxCountVisib, 0) << "10 mm > delta 5 mm";
  EXPECT_EQ(vis.instances[0].pxOccludedByUnlabelled, vis.instances[0].bop.pxCountAll);
  const cv::Mat& c = vis.instances[0].classes;
  EXPECT_EQ(c.at<unsigned char>(240, 320),
            static_cast<unsigned char>(PixelClass::OccludedByUnlabelled));
  EXPECT_EQ(c.at<unsigned char>(0, 0), static_cast<unsigned char>(PixelClass::Outside));
}

TEST(Visibility, OffImagePartCountsInPxCountAll) {
  Fixture f;
  // The box centre projects exactly on the left image border: about half of it is outside.
  const double z = 1.0;
  const double xAtBorder = (0 - 319.5) * z / 525.0;
  f.addInstance(2, at(xAtBorder, 0, z));
  f.observe({{f.box, at(xAtBorder, 0, z)}});
  const auto vis = computeVisibility(f.renderer, f.view, {f.box});
  const auto& s = vis.instances[0].bop;
  EXPECT_NEAR(s.visibFract, 0.5, 0.03);
  EXPECT_LT(s.bboxObj[0], 0) << "bbox_obj starts outside the image";
  EXPECT_EQ(s.bboxVisib[0], 0);
  EXPECT_EQ(cv::countNonZero(vis.instances[0].mask), s.pxCountVisib);
}

TEST(Visibility, CroppedCanvasCountsExactlyLikeBopsFullCanvas) {
  Fixture f;
  // Partly off the right and bottom border, and close enough to be large.
  const Eigen::Isometry3d pose =
      at(0.32, 0.2, 0.6) * Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 1, 0).normalized());
  f.addInstance(2, pose);
  f.observe({{f.box, pose}});
  const auto vis = computeVisibility(f.renderer, f.view, {f.box});
  const CameraIntrinsics& k = f.view.intrinsics;
  const CameraIntrinsics large{k.fx,        k.fy,        k.cx + k.width, k.cy + k.height,
                               3 * k.width, 3 * k.height};
  const cv::Mat full = f.renderer.render(large, {{f.box, pose}}).depth;
  EXPECT_EQ(vis.instances[0].bop.pxCountAll, cv::countNonZero(full > 0));
  EXPECT_LT(vis.instances[0].bop.visibFract, 1.0);
  EXPECT_GT(vis.instances[0].bop.visibFract, 0.05);
}

TEST(Visibility, BadInputThrows) {
  Fixture f;
  f.addInstance(2, at(0, 0, 1.5));
  EXPECT_THROW(computeVisibility(f.renderer, f.view, {f.box}), Error);  // no depth
  f.view.depth = cv::Mat::zeros(240, 320, CV_32F);
  EXPECT_THROW(computeVisibility(f.renderer, f.view, {f.box}), Error);  // wrong size
  f.view.depth = cv::Mat::zeros(480, 640, CV_32F);
  EXPECT_THROW(computeVisibility(f.renderer, f.view, {}), Error);  // no mesh handle
}

}  // namespace
}  // namespace gts
