// Renderer geometry against analytic cases: depth, silhouettes, occlusion, instance ids, padding,
// errors and thread-safety.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <thread>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "gts/common/error.h"
#include "gts/render/primitives.h"
#include "gts/render/renderer.h"

namespace gts {
namespace {

std::shared_ptr<const Mesh> share(Mesh mesh) {
  return std::make_shared<const Mesh>(std::move(mesh));
}

// Pose putting the model origin at `t` with its +z axis turned towards the camera (a half turn
// about x), so a makePlane() quad faces the camera and reads upright.
Eigen::Isometry3d facingCamera(const Eigen::Vector3d& t) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
  pose.translation() = t;
  return pose;
}

Eigen::Isometry3d at(const Eigen::Vector3d& t) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = t;
  return pose;
}

int countEqual(const cv::Mat& ids, int id) {
  return cv::countNonZero(ids == id);
}

TEST(Renderer, PlaneAtKnownDepthGivesThatDepthOverCoveredPixels) {
  Renderer renderer;
  const int plane = renderer.addMesh(share(makePlane(1.0f, 0.8f)));
  const CameraIntrinsics cam;
  const double z = 2.0;
  const RenderOutput out = renderer.render(cam, {{plane, facingCamera({0.1, -0.05, z})}});
  ASSERT_EQ(out.depth.type(), CV_32F);
  ASSERT_EQ(out.instanceId.type(), CV_32S);
  int covered = 0, checked = 0;
  for (int v = 0; v < cam.height; ++v) {
    for (int u = 0; u < cam.width; ++u) {
      // Where the pixel's ray meets z = 2, relative to the plane's centre.
      const Eigen::Vector3d p = cam.backproject(u, v, z);
      const double dx = std::abs(p.x() - 0.1) - 0.5, dy = std::abs(p.y() + 0.05) - 0.4;
      if (std::abs(dx) < 1e-3 || std::abs(dy) < 1e-3) continue;  // too close to the border
      ++checked;
      if (dx < 0 && dy < 0) {
        ++covered;
        // z in the camera frame, not the ray length (which grows off-axis).
        ASSERT_FLOAT_EQ(out.depth.at<float>(v, u), float(z)) << u << "," << v;
        ASSERT_EQ(out.instanceId.at<int>(v, u), 0);
      } else {
        ASSERT_EQ(out.depth.at<float>(v, u), 0.f) << u << "," << v;
        ASSERT_EQ(out.instanceId.at<int>(v, u), -1);
      }
    }
  }
  EXPECT_GT(covered, 20000);
  EXPECT_GT(checked, cam.width * cam.height - 2000);
}

TEST(Renderer, CubeSilhouetteAreaMatchesProjectedHull) {
  Renderer renderer;
  const float side = 0.2f;
  const int cube = renderer.addMesh(share(makeBox(side, side, side)));
  const CameraIntrinsics cam;
  Eigen::Isometry3d pose = at({0.05, 0.02, 0.9});
  pose.linear() = (Eigen::AngleAxisd(0.6, Eigen::Vector3d::UnitY()) *
                   Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitX()))
                      .toRotationMatrix();
  const RenderOutput out = renderer.render(cam, {{cube, pose}});

  // The silhouette of a convex body is the convex hull of its projected corners.
  std::vector<cv::Point2f> corners;
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d c(i & 1 ? side / 2 : -side / 2, i & 2 ? side / 2 : -side / 2,
                            i & 4 ? side / 2 : -side / 2);
    const Eigen::Vector2d px = cam.project(pose * c);
    corners.emplace_back(float(px.x()), float(px.y()));
  }
  std::vector<cv::Point2f> hull;
  cv::convexHull(corners, hull);
  const double expected = cv::contourArea(hull);
  const int pixels = countEqual(out.instanceId, 0);
  EXPECT_GT(expected, 20000.0);
  EXPECT_NEAR(pixels / expected, 1.0, 0.01) << pixels << " vs " << expected;
  EXPECT_EQ(cv::countNonZero(out.depth > 0), pixels);
}

TEST(Renderer, HiddenObjectGetsNoPixels) {
  Renderer renderer;
  const int front = renderer.addMesh(share(makeBox(0.4f, 0.4f, 0.1f)));
  const int back = renderer.addMesh(share(makeBox(0.1f, 0.1f, 0.1f)));
  const CameraIntrinsics cam;
  const std::vector<RenderInstance> scene = {{front, at({0, 0, 1.0})}, {back, at({0, 0, 2.0})}};
  const RenderOutput out = renderer.render(cam, scene);
  EXPECT_EQ(countEqual(out.instanceId, 1), 0);
  EXPECT_GT(countEqual(out.instanceId, 0), 10000);
  // The front face of the front box is at z = 0.95 wherever it is seen.
  double lo, hi;
  cv::minMaxLoc(out.depth, &lo, &hi, nullptr, nullptr, out.instanceId == 0);
  EXPECT_NEAR(lo, 0.95, 1e-6);
  EXPECT_NEAR(hi, 0.95, 1e-6);

  // Alone, the back box is in view: the test above really tested occlusion.
  const RenderOutput alone = renderer.render(cam, {scene[1]});
  EXPECT_GT(countEqual(alone.instanceId, 0), 500);
}

TEST(Renderer, InstanceIdsAreIndicesIntoTheInstanceVector) {
  Renderer renderer;
  const int box = renderer.addMesh(share(makeBox(0.1f, 0.1f, 0.1f)));
  const int sphere = renderer.addMesh(share(makeUvSphere(0.05f, 32, 16)));
  const int empty = renderer.addMesh(share(Mesh{}));
  EXPECT_EQ(renderer.meshCount(), 3u);
  const CameraIntrinsics cam;
  const std::vector<Eigen::Vector3d> where = {{-0.3, 0, 1}, {0, 0, 1}, {0.3, 0, 1}, {0, 0.2, 1}};
  // The same mesh twice, and an empty mesh that must simply never be hit.
  const std::vector<RenderInstance> scene = {{sphere, at(where[0])},
                                             {box, at(where[1])},
                                             {empty, at({0, 0, 0.5})},
                                             {box, at(where[2])},
                                             {sphere, at(where[3])}};
  const RenderOutput out = renderer.render(cam, scene);
  const int expectedId[] = {0, 1, 3, 4};
  for (int k = 0; k < 4; ++k) {
    const Eigen::Vector2d px = cam.project(where[std::size_t(k)]);
    EXPECT_EQ(out.instanceId.at<int>(int(px.y()), int(px.x())), expectedId[k]) << k;
    EXPECT_GT(countEqual(out.instanceId, expectedId[k]), 300) << k;
  }
  EXPECT_EQ(countEqual(out.instanceId, 2), 0);
  EXPECT_EQ(cv::countNonZero(out.instanceId >= 0), cv::countNonZero(out.depth > 0));
}

TEST(Renderer, EmptyInstanceListIsAllBackground) {
  Renderer renderer;
  const CameraIntrinsics cam;
  RenderOptions options;
  options.normals = options.color = true;
  const RenderOutput out = renderer.render(cam, {}, options);
  ASSERT_EQ(out.depth.size(), cv::Size(cam.width, cam.height));
  EXPECT_EQ(cv::countNonZero(out.depth), 0);
  EXPECT_EQ(cv::countNonZero(out.instanceId != -1), 0);
  EXPECT_EQ(out.normals.type(), CV_32FC3);
  EXPECT_EQ(cv::norm(out.normals, cv::NORM_INF), 0.0);
  EXPECT_EQ(out.color.type(), CV_8UC3);
  EXPECT_EQ(cv::norm(out.color, cv::NORM_INF), 0.0);
}

TEST(Renderer, OnlyRequestedImagesAreProduced) {
  Renderer renderer;
  const int box = renderer.addMesh(share(makeBox(0.1f, 0.1f, 0.1f)));
  RenderOptions options;
  options.instanceId = false;
  const RenderOutput out = renderer.render(CameraIntrinsics{}, {{box, at({0, 0, 1})}}, options);
  EXPECT_FALSE(out.depth.empty());
  EXPECT_TRUE(out.instanceId.empty());
  EXPECT_TRUE(out.normals.empty());
  EXPECT_TRUE(out.color.empty());
}

TEST(Renderer, PaddedCameraSeesTheSameObjectShiftedByPad) {
  Renderer renderer;
  const int box = renderer.addMesh(share(makeBox(0.2f, 0.2f, 0.2f)));
  CameraIntrinsics cam;
  cam.width = 200;
  cam.height = 150;
  cam.cx = 99.5;
  cam.cy = 74.5;
  // Straddles the right image edge, so part of it is only seen on the padded canvas.
  const std::vector<RenderInstance> scene = {{box, at({0.2, 0.02, 1.0})}};
  const int pad = 40;
  const RenderOutput plain = renderer.render(cam, scene);
  const RenderOutput padded = renderer.render(cam.padded(pad), scene);
  ASSERT_EQ(padded.depth.size(), cv::Size(cam.width + 2 * pad, cam.height + 2 * pad));
  const cv::Rect inner(pad, pad, cam.width, cam.height);
  EXPECT_EQ(cv::norm(padded.depth(inner), plain.depth, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(padded.instanceId(inner), plain.instanceId, cv::NORM_INF), 0.0);
  const int inside = countEqual(plain.instanceId, 0);
  EXPECT_GT(inside, 1000);
  EXPECT_GT(countEqual(padded.instanceId, 0), inside + 500);
}

TEST(Renderer, ImageSizeNotAMultipleOfTheTileIsFullyRendered) {
  Renderer renderer;
  const int plane = renderer.addMesh(share(makePlane(10.f, 10.f)));
  CameraIntrinsics cam;
  cam.width = 37;
  cam.height = 23;
  cam.cx = 18;
  cam.cy = 11;
  const RenderOutput out = renderer.render(cam, {{plane, facingCamera({0, 0, 1})}});
  EXPECT_EQ(countEqual(out.instanceId, 0), cam.width * cam.height);
}

TEST(Renderer, BadMeshHandleThrows) {
  Renderer renderer;
  const int box = renderer.addMesh(share(makeBox(0.1f, 0.1f, 0.1f)));
  const CameraIntrinsics cam;
  EXPECT_THROW(renderer.render(cam, {{box, at({0, 0, 1})}, {box + 1, at({0, 0, 1})}}), Error);
  EXPECT_THROW(renderer.render(cam, {{-1, at({0, 0, 1})}}), Error);
  Renderer none;
  EXPECT_THROW(none.render(cam, {{0, at({0, 0, 1})}}), Error);
}

TEST(Renderer, InvalidInputsThrow) {
  Renderer renderer;
  EXPECT_THROW(renderer.addMesh(nullptr), Error);
  Mesh broken = makeBox(0.1f, 0.1f, 0.1f);
  broken.triangles.push_back({0, 1, int(broken.vertices.size())});
  EXPECT_THROW(renderer.addMesh(share(broken)), Error);
  EXPECT_EQ(renderer.meshCount(), 0u);

  const int box = renderer.addMesh(share(makeBox(0.1f, 0.1f, 0.1f)));
  CameraIntrinsics cam;
  cam.fx = 0;
  EXPECT_THROW(renderer.render(cam, {{box, at({0, 0, 1})}}), Error);
  Eigen::Isometry3d nan = at({0, 0, 1});
  nan.translation().x() = std::nan("");
  EXPECT_THROW(renderer.render(CameraIntrinsics{}, {{box, nan}}), Error);
}

TEST(Renderer, ConcurrentRendersGiveIdenticalResults) {
  Renderer renderer;
  const int sphere = renderer.addMesh(share(makeUvSphere(0.1f, 64, 32)));
  const int box = renderer.addMesh(share(makeBox(0.15f, 0.1f, 0.12f, 4)));
  const CameraIntrinsics cam;
  Eigen::Isometry3d tilted = at({0.1, 0.05, 0.9});
  tilted.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 1, 0).normalized()).matrix();
  const std::vector<RenderInstance> scene = {{sphere, at({-0.1, 0, 1})}, {box, tilted}};
  RenderOptions options;
  options.normals = options.color = true;
  options.threads = 1;
  const RenderOutput reference = renderer.render(cam, scene, options);
  options.threads = 2;

  auto same = [&](const RenderOutput& o) {
    return cv::norm(o.depth, reference.depth, cv::NORM_INF) == 0 &&
           cv::norm(o.instanceId, reference.instanceId, cv::NORM_INF) == 0 &&
           cv::norm(o.normals, reference.normals, cv::NORM_INF) == 0 &&
           cv::norm(o.color, reference.color, cv::NORM_INF) == 0;
  };
  bool ok[2] = {true, true};
  std::vector<std::thread> threads;
  for (int t = 0; t < 2; ++t) {
    threads.emplace_back([&, t] {
      for (int i = 0; i < 5; ++i)
        ok[t] = ok[t] && same(renderer.render(cam, scene, options));
    });
  }
  for (auto& t : threads)
    t.join();
  EXPECT_TRUE(ok[0]);
  EXPECT_TRUE(ok[1]);
  EXPECT_GT(countEqual(reference.instanceId, 0), 1000);
  EXPECT_GT(countEqual(reference.instanceId, 1), 1000);
}

}  // namespace
}  // namespace gts
