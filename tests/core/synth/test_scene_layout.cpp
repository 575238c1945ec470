// Scene layouts: objects rest on the table, never interpenetrate, cameras follow the spec, and
// every scene has imposters and a deliberate hidden-object setup.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "gts/synth/objects.h"
#include "gts/synth/scene_layout.h"

namespace gts::synth {
namespace {

std::vector<cv::Point2f> footprintHull(const ObjectSpec& o, const Eigen::Isometry3d& pose) {
  std::vector<cv::Point2f> pts, hull;
  for (const auto& v : o.mesh->vertices) {
    const Eigen::Vector3d p = pose * v.cast<double>();
    pts.emplace_back(static_cast<float>(p.x()), static_cast<float>(p.y()));
  }
  cv::convexHull(pts, hull);
  return hull;
}

class SynthLayout : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    options_ = new SynthOptions();
    options_->objects = 14;  // more than one period of the object pattern, still quick to make
    catalogue_ = new std::vector<ObjectSpec>(buildCatalogue(*options_, PhotoLibrary()));
  }
  static void TearDownTestSuite() {
    delete catalogue_;
    delete options_;
  }
  static SynthOptions* options_;
  static std::vector<ObjectSpec>* catalogue_;
};
SynthOptions* SynthLayout::options_ = nullptr;
std::vector<ObjectSpec>* SynthLayout::catalogue_ = nullptr;

TEST_F(SynthLayout, ObjectsRestOnTheTableWithoutInterpenetrating) {
  for (int s = 0; s < options_->scenes; ++s) {
    SCOPED_TRACE("scene " + std::to_string(s));
    const SceneLayout l = layoutScene(*options_, *catalogue_, s);
    std::vector<std::vector<cv::Point2f>> hulls;
    int trainingInstances = 0, imposters = 0;
    for (const auto& p : l.placements) {
      const ObjectSpec& o = (*catalogue_)[p.object];
      double minZ = 1e9;
      for (const auto& v : o.mesh->vertices)
        minZ = std::min(minZ, (p.modelToScene * v.cast<double>()).z());
      EXPECT_NEAR(minZ, 0.0, 1e-6) << o.name;
      hulls.push_back(footprintHull(o, p.modelToScene));
      (o.imposter ? imposters : trainingInstances)++;
    }
    for (std::size_t i = 0; i < hulls.size(); ++i)
      for (std::size_t j = i + 1; j < hulls.size(); ++j) {
        std::vector<cv::Point2f> inter;
        const float area = cv::intersectConvexConvex(hulls[i], hulls[j], inter);
        EXPECT_LT(area, 1e-7f) << "placements " << i << " and " << j << " overlap";
      }
    EXPECT_GE(trainingInstances, options_->minObjectsPerScene - 1);  // a failed draw may drop one
    EXPECT_LE(trainingInstances, options_->maxObjectsPerScene);
    EXPECT_GE(imposters, 1);
    bool hidden = false;
    for (const auto& p : l.placements)
      hidden = hidden || p.hiddenBehind;
    EXPECT_TRUE(hidden);
  }
}

TEST_F(SynthLayout, CamerasCircleAtTableHeightLookingAtTheObjects) {
  for (int s = 0; s < options_->scenes; ++s) {
    const SceneLayout l = layoutScene(*options_, *catalogue_, s);
    const int n = static_cast<int>(l.cameraToScene.size());
    EXPECT_GE(n, 12);  // 60 % of 20
    EXPECT_LE(n, 20);
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    for (const auto& p : l.placements)
      centre += p.modelToScene * (*catalogue_)[p.object].bounds().center();
    centre /= static_cast<double>(l.placements.size());
    for (const auto& c : l.cameraToScene) {
      const Eigen::Vector3d eye = c.translation();
      EXPECT_GE(eye.z(), 0.3);
      EXPECT_LE(eye.z(), 0.6);
      const double dist = eye.norm();  // eyes are placed around the table origin
      EXPECT_GE(dist, 0.74);
      EXPECT_LE(dist, 1.21);
      // The optical axis passes through the objects' centre.
      const Eigen::Vector3d axis = c.linear().col(2);
      EXPECT_LT((centre - eye).normalized().cross(axis).norm(), 1e-9);
    }
  }
}

TEST_F(SynthLayout, FewViewsAreAllKeptAndInstancesCounted) {
  const SynthOptions small = SynthOptions::small();
  const auto cat = buildCatalogue(small, PhotoLibrary());
  for (int s = 0; s < small.scenes; ++s) {
    const SceneLayout l = layoutScene(small, cat, s);
    EXPECT_EQ(static_cast<int>(l.cameraToScene.size()), small.viewsPerScene);
    for (std::size_t i = 0; i < l.placements.size(); ++i) {
      int before = 0;
      for (std::size_t j = 0; j < i; ++j)
        before += l.placements[j].object == l.placements[i].object;
      EXPECT_EQ(l.placements[i].instanceIndex, before);
    }
  }
}

TEST(SynthFootprint, OverlapTests) {
  Footprint a, b;
  a.radius = 0.05;
  b.radius = 0.05;
  b.centre = {0.095, 0};
  EXPECT_TRUE(footprintsOverlap(a, b, 0.0));
  b.centre = {0.105, 0};
  EXPECT_FALSE(footprintsOverlap(a, b, 0.0));
  EXPECT_TRUE(footprintsOverlap(a, b, 0.01));
  Footprint r;
  r.halfX = 0.1, r.halfY = 0.02, r.yaw = 0.0, r.centre = {0, 0.1};
  EXPECT_FALSE(footprintsOverlap(a, r, 0.0));
  r.yaw = 1.5707963;  // turned upright, it reaches into the circle
  EXPECT_TRUE(footprintsOverlap(a, r, 0.0));
  Footprint s = r;
  s.centre = {0.03, 0.1};
  EXPECT_TRUE(footprintsOverlap(r, s, 0.0));
  s.centre = {0.05, 0.1};
  EXPECT_FALSE(footprintsOverlap(r, s, 0.0));
}

}  // namespace
}  // namespace gts::synth
