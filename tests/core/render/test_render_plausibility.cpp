// The renderer's own checks: what reaches Embree (which aborts the process on a ray or bound it
// cannot represent) is plausible, or the call is a gts::Error.
#include <gtest/gtest.h>

#include <memory>

#include "gts/common/error.h"
#include "gts/render/renderer.h"

namespace gts {
namespace {

// What reaches Embree when a reader forgets a check: an error, never an abort.
TEST(BadRender, ImplausibleCameraAndPoseAreErrors) {
  Renderer r;
  Mesh m;
  m.vertices = {{0, 0, 0}, {0.1f, 0, 0}, {0, 0.1f, 0}};
  m.triangles = {{0, 1, 2}};
  const int h = r.addMesh(std::make_shared<const Mesh>(m));
  CameraIntrinsics k;
  k.fx = k.fy = 1e-30;
  RenderInstance inst{h, Eigen::Isometry3d::Identity()};
  inst.pose.translation() = Eigen::Vector3d(0, 0, 1);
  EXPECT_THROW(r.render(k, {inst}, RenderOptions{}), Error);
  k.fx = k.fy = 525;
  inst.pose.translation() = Eigen::Vector3d(1e308, 0, 1);
  EXPECT_THROW(r.render(k, {inst}, RenderOptions{}), Error);
  Mesh far = m;
  far.vertices[1] = {3e38f, 0, 0};
  EXPECT_THROW(r.addMesh(std::make_shared<const Mesh>(far)), Error);
}

}  // namespace
}  // namespace gts
