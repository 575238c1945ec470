// The ground truth of a view, on hand-built scenes whose answers are known: a box fully hidden
// behind a bigger one has fraction 0, a lone box inside the image 1, one cut by the image border
// less than 1 even though nothing occludes it. And the sensor model's basic properties.
#include <gtest/gtest.h>

#include <cmath>

#include <opencv2/core.hpp>

#include "gts/synth/camera_poses.h"
#include "gts/synth/meshes.h"
#include "gts/synth/scene_render.h"
#include "gts/synth/sensor_model.h"

namespace gts::synth {
namespace {

struct Fixture {
  Renderer renderer;
  int big = 0, small = 0, table = 0;
  Eigen::AlignedBox3d bigBounds, smallBounds, tableBounds;
  Fixture() {
    auto b = std::make_shared<Mesh>(makeBoxMesh(0.3, 0.1, 0.3, boxAtlas(0.3, 0.1)));
    auto s = std::make_shared<Mesh>(makeBoxMesh(0.08, 0.06, 0.1, boxAtlas(0.08, 0.06)));
    auto t = std::make_shared<Mesh>(makeTableMesh(2.0));
    bigBounds = {b->minCorner().cast<double>(), b->maxCorner().cast<double>()};
    smallBounds = {s->minCorner().cast<double>(), s->maxCorner().cast<double>()};
    tableBounds = {t->minCorner().cast<double>(), t->maxCorner().cast<double>()};
    big = renderer.addMesh(b);
    small = renderer.addMesh(s);
    table = renderer.addMesh(t);
  }
  RenderItem item(int mesh, const Eigen::AlignedBox3d& bounds, const Eigen::Vector3d& at, int obj) {
    RenderItem it;
    it.mesh = mesh;
    it.bounds = bounds;
    it.modelToScene = Eigen::Translation3d(at) * Eigen::Isometry3d::Identity();
    it.groundTruth = obj > 0;
    it.objectId = obj;
    return it;
  }
};

// A camera 1 m in front of the scene origin (on -y), at table height 0.15, looking along +y.
Eigen::Isometry3d frontCamera() {
  return lookAt(Eigen::Vector3d(0, -1.0, 0.15), Eigen::Vector3d(0, 0, 0.15));
}

TEST(SynthSceneRender, HiddenObjectHasFractionZeroAndLoneObjectOne) {
  Fixture f;
  const CameraIntrinsics k = testIntrinsics(640, 480);
  std::vector<RenderItem> items = {
      f.item(f.table, f.tableBounds, {0, 0, 0}, 0),
      f.item(f.big, f.bigBounds, {0, 0, 0}, 0),          // an imposter-like occluder: no GT
      f.item(f.small, f.smallBounds, {0, 0.15, 0}, 1),   // right behind the big box
      f.item(f.small, f.smallBounds, {0.35, 0, 0}, 2),   // free, inside the image
      f.item(f.small, f.smallBounds, {-0.58, 0, 0}, 3),  // cut by the left image border
  };
  const SceneViewRender v = renderSceneView(f.renderer, items, k, frontCamera());
  ASSERT_EQ(v.instances.size(), 3u);
  ASSERT_EQ(v.masks.size(), 3u);
  ASSERT_EQ(v.masksVisib.size(), 3u);

  const GtInstance& hidden = v.instances[0];
  EXPECT_EQ(hidden.objectId, 1);
  ASSERT_TRUE(hidden.stats);
  EXPECT_GT(hidden.stats->pxCountAll, 500);  // it has a silhouette, just no visible pixel
  EXPECT_EQ(hidden.stats->pxCountVisib, 0);
  EXPECT_EQ(*hidden.visibleFraction, 0.0);
  EXPECT_EQ(hidden.label, VisibilityLabel::FullyOccluded);
  EXPECT_EQ(hidden.stats->bboxVisib, Eigen::Vector4i(-1, -1, 0, 0));

  const GtInstance& lone = v.instances[1];
  EXPECT_EQ(*lone.visibleFraction, 1.0);
  EXPECT_EQ(lone.stats->pxCountAll, lone.stats->pxCountVisib);
  EXPECT_EQ(lone.label, VisibilityLabel::Visible);
  EXPECT_EQ(lone.stats->bboxObj, lone.stats->bboxVisib);
  EXPECT_EQ(cv::countNonZero(v.masks[1]), lone.stats->pxCountAll);

  // Nothing occludes it, but part of its silhouette is off the image: counted on the unbounded
  // canvas, the fraction is the in-image share.
  const GtInstance& cut = v.instances[2];
  EXPECT_GT(*cut.visibleFraction, 0.05);
  EXPECT_LT(*cut.visibleFraction, 0.95);
  EXPECT_EQ(cut.label, VisibilityLabel::Partial);
  EXPECT_LT(cut.stats->bboxObj[0], 0);  // the full silhouette's box starts left of the image
  EXPECT_EQ(cut.stats->bboxVisib[0], 0);
  EXPECT_EQ(cv::countNonZero(v.masks[2]), cut.stats->pxCountVisib);

  // The silhouette of the cut object on a padded canvas counts the same pixels.
  const CameraIntrinsics padded = k.padded(400);
  const RenderOutput alone = f.renderer.render(
      padded, {RenderInstance{f.small, frontCamera().inverse() * items[4].modelToScene}});
  EXPECT_EQ(cv::countNonZero(alone.depth > 0), cut.stats->pxCountAll);
}

TEST(SynthSceneRender, ValidDepthCountUsesTheGivenDepth) {
  Fixture f;
  const CameraIntrinsics k = testIntrinsics(640, 480);
  std::vector<RenderItem> items = {f.item(f.small, f.smallBounds, {0, 0, 0}, 5)};
  SceneViewRender v = renderSceneView(f.renderer, items, k, frontCamera());
  cv::Mat depth = v.clean.depth.clone();
  countValidDepth(v, depth);
  EXPECT_EQ(v.instances[0].stats->pxCountValid, v.instances[0].stats->pxCountAll);
  depth.colRange(0, 320).setTo(0);
  countValidDepth(v, depth);
  EXPECT_LT(v.instances[0].stats->pxCountValid, v.instances[0].stats->pxCountAll);
  EXPECT_GT(v.instances[0].stats->pxCountValid, 0);
}

TEST(SynthSceneRender, LabelPolicy) {
  EXPECT_EQ(labelForFraction(0.0), VisibilityLabel::FullyOccluded);
  EXPECT_EQ(labelForFraction(0.009), VisibilityLabel::FullyOccluded);
  EXPECT_EQ(labelForFraction(0.5), VisibilityLabel::Partial);
  EXPECT_EQ(labelForFraction(0.96), VisibilityLabel::Visible);
  EXPECT_EQ(labelForFraction(1.0), VisibilityLabel::Visible);
}

TEST(SynthSensorModel, QuantizesNoisesAndDropsEdges) {
  const SensorModel s;
  // Disparity steps of 1/8 px: at 1 m, adjacent depth levels are ~2.9 mm apart.
  const double q1 = quantizeDepth(1.0, s);
  EXPECT_NEAR(q1, 1.0, 0.002);
  EXPECT_NEAR(quantizeDepth(1.001, s), q1, 1e-12);
  const double bf = s.baseline * s.disparityFocal;
  EXPECT_NEAR(bf / q1 * s.subpixel, std::round(bf / q1 * s.subpixel), 1e-9);

  // A fronto-parallel wall at 1 m with a square at 0.6 m in front.
  const CameraIntrinsics k = testIntrinsics(160, 120);
  RenderOutput clean;
  clean.depth = cv::Mat(120, 160, CV_32F, cv::Scalar(1.0f));
  clean.depth(cv::Rect(60, 40, 40, 40)).setTo(0.6f);
  clean.normals = cv::Mat(120, 160, CV_32FC3, cv::Scalar(0, 0, -1));
  Rng rng(1);
  const cv::Mat d = simulateDepth(clean, k, s, rng);
  // Edges of the square lose their depth on both sides.
  EXPECT_EQ(d.at<float>(60, 59), 0.f);
  EXPECT_EQ(d.at<float>(60, 60), 0.f);
  EXPECT_EQ(d.at<float>(60, 99), 0.f);
  EXPECT_EQ(d.at<float>(60, 100), 0.f);
  // Inside: noisy, quantized values near the truth, with a spread that grows with depth.
  auto spread = [&](cv::Rect r, double truth) {
    double sq = 0;
    int n = 0;
    for (int y = r.y; y < r.y + r.height; ++y)
      for (int x = r.x; x < r.x + r.width; ++x)
        if (d.at<float>(y, x) > 0) sq += std::pow(d.at<float>(y, x) - truth, 2), ++n;
    EXPECT_GT(n, r.area() * 9 / 10);
    return std::sqrt(sq / n);
  };
  const double nearSpread = spread({65, 45, 30, 30}, 0.6), farSpread = spread({5, 5, 40, 30}, 1.0);
  EXPECT_LT(nearSpread, 0.004);
  EXPECT_GT(farSpread, nearSpread);
  // Surfaces seen at grazing angles get no depth: near the image centre the rays are almost
  // parallel to a wall facing +y.
  clean.normals.setTo(cv::Scalar(0, 1, 0));
  Rng rng2(1);
  EXPECT_EQ(cv::countNonZero(simulateDepth(clean, k, s, rng2)(cv::Rect(70, 50, 20, 20))), 0);
}

}  // namespace
}  // namespace gts::synth
