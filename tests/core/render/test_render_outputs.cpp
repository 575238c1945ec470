// The output images are recycled between renders (see core/render/output_pool.cpp): images a
// caller still holds must never be reused, and recycled images must behave like ordinary ones.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <opencv2/core.hpp>

#include "gts/render/primitives.h"
#include "gts/render/renderer.h"

namespace gts {
namespace {

Eigen::Isometry3d at(const Eigen::Vector3d& t) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = t;
  return pose;
}

RenderOptions everything() {
  RenderOptions options;
  options.normals = options.color = true;
  return options;
}

bool identical(const RenderOutput& a, const RenderOutput& b) {
  return cv::norm(a.depth, b.depth, cv::NORM_INF) == 0 &&
         cv::norm(a.instanceId, b.instanceId, cv::NORM_INF) == 0 &&
         cv::norm(a.normals, b.normals, cv::NORM_INF) == 0 &&
         cv::norm(a.color, b.color, cv::NORM_INF) == 0;
}

RenderOutput deepCopy(const RenderOutput& o) {
  return {o.depth.clone(), o.instanceId.clone(), o.normals.clone(), o.color.clone()};
}

TEST(RenderOutputs, HeldImagesAreNotOverwrittenByLaterRenders) {
  Renderer renderer;
  const int box = renderer.addMesh(std::make_shared<const Mesh>(makeBox(0.2f, 0.2f, 0.2f)));
  const CameraIntrinsics cam;
  const RenderOutput first = renderer.render(cam, {{box, at({-0.1, 0, 1})}}, everything());
  const RenderOutput firstCopy = deepCopy(first);
  for (int i = 0; i < 4; ++i) {
    const RenderOutput other = renderer.render(cam, {{box, at({0.1 * i, 0, 1.5})}}, everything());
    EXPECT_FALSE(identical(other, first));
  }
  EXPECT_TRUE(identical(first, firstCopy));
}

TEST(RenderOutputs, RecycledImagesCarryNoStaleContent) {
  Renderer renderer;
  const int box = renderer.addMesh(std::make_shared<const Mesh>(makeBox(0.3f, 0.3f, 0.3f)));
  const CameraIntrinsics cam;
  // Render something, drop it, then render nothing into (very likely) the same buffers.
  renderer.render(cam, {{box, at({0, 0, 1})}}, everything());
  const RenderOutput empty = renderer.render(cam, {}, everything());
  EXPECT_EQ(cv::countNonZero(empty.depth), 0);
  EXPECT_EQ(cv::countNonZero(empty.instanceId != -1), 0);
  renderer.render(cam, {{box, at({0, 0, 1})}}, everything());
  const RenderOutput empty2 = renderer.render(cam, {{box, at({0, 0, -1})}}, everything());
  EXPECT_EQ(cv::countNonZero(empty2.depth), 0);  // behind the camera: nothing hit
  EXPECT_EQ(cv::norm(empty2.color, cv::NORM_INF), 0.0);
}

TEST(RenderOutputs, ImagesBehaveLikeOrdinaryMats) {
  Renderer renderer;
  const int box = renderer.addMesh(std::make_shared<const Mesh>(makeBox(0.3f, 0.3f, 0.3f)));
  RenderOutput out = renderer.render(CameraIntrinsics{}, {{box, at({0, 0, 1})}}, everything());
  cv::Mat shared = out.depth;  // shares the buffer
  out = RenderOutput{};
  EXPECT_GT(cv::countNonZero(shared), 1000);
  shared.create(7, 9, CV_16UC2);  // reallocation through the same allocator, another size
  shared.setTo(cv::Scalar::all(3));
  EXPECT_EQ(shared.at<cv::Vec2w>(6, 8), cv::Vec2w(3, 3));
  cv::Mat roi = shared(cv::Rect(1, 1, 3, 3)).clone();
  EXPECT_EQ(roi.at<cv::Vec2w>(0, 0), cv::Vec2w(3, 3));
  shared.release();
}

}  // namespace
}  // namespace gts
