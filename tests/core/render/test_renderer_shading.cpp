// Renderer normals and colours against analytic cases.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <opencv2/core.hpp>

#include "gts/render/primitives.h"
#include "gts/render/renderer.h"

namespace gts {
namespace {

std::shared_ptr<const Mesh> share(Mesh mesh) {
  return std::make_shared<const Mesh>(std::move(mesh));
}

Eigen::Isometry3d at(const Eigen::Vector3d& t, double halfTurnsAboutX = 0) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = Eigen::AngleAxisd(M_PI * halfTurnsAboutX, Eigen::Vector3d::UnitX()).matrix();
  pose.translation() = t;
  return pose;
}

RenderOptions shaded() {
  RenderOptions options;
  options.normals = options.color = true;
  return options;
}

cv::Vec3f normalAt(const RenderOutput& out, const CameraIntrinsics& cam, const Eigen::Vector3d& p) {
  const Eigen::Vector2d px = cam.project(p);
  return out.normals.at<cv::Vec3f>(int(std::lround(px.y())), int(std::lround(px.x())));
}

// Every pixel of `ids` equal to 0 has normal (0, 0, -1); returns how many there were.
int expectFacingCamera(const RenderOutput& out) {
  int n = 0;
  for (int v = 0; v < out.normals.rows; ++v) {
    for (int u = 0; u < out.normals.cols; ++u) {
      if (out.instanceId.at<int>(v, u) != 0) {
        EXPECT_EQ(out.normals.at<cv::Vec3f>(v, u), cv::Vec3f(0, 0, 0));
        continue;
      }
      const cv::Vec3f nrm = out.normals.at<cv::Vec3f>(v, u);
      EXPECT_NEAR(nrm[0], 0, 1e-6);
      EXPECT_NEAR(nrm[1], 0, 1e-6);
      EXPECT_NEAR(nrm[2], -1, 1e-6);
      ++n;
    }
  }
  return n;
}

TEST(RendererShading, NormalsOfAPlaneFacingTheCameraPointBackAtIt) {
  Renderer renderer;
  const int withNormals = renderer.addMesh(share(makePlane(0.3f, 0.3f, 3)));
  Mesh bare = makePlane(0.3f, 0.3f, 3);
  bare.normals.clear();  // geometric normals then
  const int withoutNormals = renderer.addMesh(share(bare));
  const CameraIntrinsics cam;
  for (int mesh : {withNormals, withoutNormals}) {
    // Facing the camera, and turned away from it (its back is seen: the normal is flipped).
    for (double turns : {1.0, 0.0}) {
      const RenderOutput out = renderer.render(cam, {{mesh, at({0.05, 0, 1.2}, turns)}}, shaded());
      EXPECT_GT(expectFacingCamera(out), 5000) << mesh << " " << turns;
    }
  }
}

TEST(RendererShading, SphereNormalsAreRadial) {
  Renderer renderer;
  const float r = 0.15f;
  const int sphere = renderer.addMesh(share(makeUvSphere(r, 128, 64)));
  const CameraIntrinsics cam;
  const Eigen::Vector3d c(0.05, -0.03, 1.0);
  const RenderOutput out = renderer.render(cam, {{sphere, at(c)}}, shaded());
  int checked = 0;
  for (int v = 0; v < cam.height; v += 7) {
    for (int u = 0; u < cam.width; u += 7) {
      if (out.instanceId.at<int>(v, u) != 0) continue;
      const Eigen::Vector3d p = cam.backproject(u, v, out.depth.at<float>(v, u));
      const Eigen::Vector3d radial = (p - c).normalized();
      if (radial.z() > -0.3) continue;  // near the silhouette the tessellation dominates
      const cv::Vec3f n = out.normals.at<cv::Vec3f>(v, u);
      EXPECT_NEAR(cv::norm(n), 1.0, 1e-5);
      EXPECT_GT(radial.dot(Eigen::Vector3d(n[0], n[1], n[2])), 0.999) << u << "," << v;
      ++checked;
    }
  }
  EXPECT_GT(checked, 100);
  const cv::Vec3f front = normalAt(out, cam, c - Eigen::Vector3d(0, 0, r));
  EXPECT_LT(front[2], -0.99f);
}

TEST(RendererShading, TexturedQuadShowsEachQuadrantsColour) {
  // Texture rows from the top: red | green over blue | white (BGR).
  const cv::Vec3b red(0, 0, 255), green(0, 255, 0), blue(255, 0, 0), white(255, 255, 255);
  cv::Mat texture(64, 64, CV_8UC3);
  texture(cv::Rect(0, 0, 32, 32)).setTo(cv::Scalar(red));
  texture(cv::Rect(32, 0, 32, 32)).setTo(cv::Scalar(green));
  texture(cv::Rect(0, 32, 32, 32)).setTo(cv::Scalar(blue));
  texture(cv::Rect(32, 32, 32, 32)).setTo(cv::Scalar(white));
  Mesh quad = makePlane(0.4f, 0.4f);
  quad.texture = texture;
  Renderer renderer;
  const int mesh = renderer.addMesh(share(quad));
  const CameraIntrinsics cam;
  const double z = 1.0;
  // Facing the camera the quad reads upright: its +y (texture top, v = 1) is image up.
  const RenderOutput out = renderer.render(cam, {{mesh, at({0, 0, z}, 1.0)}}, shaded());

  int counts[4] = {0, 0, 0, 0};
  for (int v = 0; v < cam.height; ++v) {
    for (int u = 0; u < cam.width; ++u) {
      const Eigen::Vector3d p = cam.backproject(u, v, z);
      // Inside the quad and clear of the bilinear blend across the middle lines.
      if (std::abs(p.x()) > 0.19 || std::abs(p.y()) > 0.19) continue;
      if (std::abs(p.x()) < 0.01 || std::abs(p.y()) < 0.01) continue;
      const int q = (p.x() > 0 ? 1 : 0) + (p.y() > 0 ? 2 : 0);
      const cv::Vec3b expected[] = {red, green, blue, white};
      ASSERT_EQ(out.color.at<cv::Vec3b>(v, u), expected[q]) << u << "," << v;
      ++counts[q];
    }
  }
  for (int c : counts)
    EXPECT_GT(c, 5000);
  EXPECT_EQ(out.color.at<cv::Vec3b>(0, 0), cv::Vec3b(0, 0, 0));  // background is black
}

TEST(RendererShading, TextureIsSampledBilinearly) {
  // A 2 x 1 texture, black then white: along the quad colour ramps linearly from 0 to 255.
  cv::Mat texture(1, 2, CV_8UC3);
  texture.at<cv::Vec3b>(0, 0) = cv::Vec3b(0, 0, 0);
  texture.at<cv::Vec3b>(0, 1) = cv::Vec3b(255, 255, 255);
  Mesh quad = makePlane(0.4f, 0.4f);
  quad.texture = texture;
  Renderer renderer;
  const int mesh = renderer.addMesh(share(quad));
  const CameraIntrinsics cam;
  const RenderOutput out = renderer.render(cam, {{mesh, at({0, 0, 1.0}, 1.0)}}, shaded());
  for (double x : {-0.15, -0.05, 0.0, 0.1, 0.17}) {
    const Eigen::Vector2d px = cam.project({x, 0.03, 1.0});
    const int u = int(std::lround(px.x())), v = int(std::lround(px.y()));
    const double s = cam.backproject(u, v, 1.0).x() / 0.4 + 0.5;  // texture u at that pixel
    EXPECT_NEAR(out.color.at<cv::Vec3b>(v, u)[1], 255 * s, 1.0) << x;
  }
}

TEST(RendererShading, VertexColoursThenGreyWhenUntextured) {
  Mesh coloured = makePlane(0.3f, 0.3f);
  coloured.colors.assign(coloured.vertices.size(), Eigen::Vector3f(1.0f, 0.2f, 0.0f));  // RGB
  Mesh plain = makePlane(0.3f, 0.3f);
  Renderer renderer;
  const int a = renderer.addMesh(share(coloured));
  const int b = renderer.addMesh(share(plain));
  const CameraIntrinsics cam;
  const RenderOutput out =
      renderer.render(cam, {{a, at({-0.2, 0, 1}, 1.0)}, {b, at({0.2, 0, 1}, 1.0)}}, shaded());
  const Eigen::Vector2d pa = cam.project({-0.2, 0, 1}), pb = cam.project({0.2, 0, 1});
  EXPECT_EQ(out.color.at<cv::Vec3b>(int(pa.y()), int(pa.x())), cv::Vec3b(0, 51, 255));
  EXPECT_EQ(out.color.at<cv::Vec3b>(int(pb.y()), int(pb.x())), cv::Vec3b(128, 128, 128));
}

}  // namespace
}  // namespace gts
