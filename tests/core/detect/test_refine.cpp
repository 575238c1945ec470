// ICP refinement of a declared pose: a model's own cloud seen at a known pose is brought back
// to that pose from a few millimetres and degrees off, in rounds that a Cancel can stop.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>

#include "detect_data.h"
#include "gts/detect/refine.h"
#include "gts/detect/training.h"

namespace gts::detect {
namespace {

const ModelSet& models() {
  return test::smallDetectModels();
}

struct Case {
  Eigen::Isometry3d truth, start;
  std::vector<Eigen::Vector3f> points;  // camera frame
};

// The front half of object 0's cloud (as a camera sees it) at 70 cm; RANSAC's pose 4 mm and
// 3 degrees off.
Case offCase() {
  Case c;
  c.truth = Eigen::Isometry3d::Identity();
  c.truth.translate(Eigen::Vector3d(0.05, -0.02, 0.7));
  c.truth.rotate(Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitY()));
  c.start = c.truth;
  c.start.translate(Eigen::Vector3d(0.003, -0.002, 0.002));
  c.start.rotate(Eigen::AngleAxisd(3 * M_PI / 180, Eigen::Vector3d(1, 1, 0).normalized()));
  for (const Eigen::Vector3f& p : models().objects[0].cloud) {
    const Eigen::Vector3f q = (c.truth * p.cast<double>()).cast<float>();
    if (q.z() < float(c.truth.translation().z())) c.points.push_back(q);
  }
  return c;
}

// Mean distance from each seen point to the nearest model point placed at `pose`.
double residual(const Case& c, const Eigen::Isometry3d& pose) {
  double sum = 0;
  for (const Eigen::Vector3f& p : c.points) {
    double nearest = 1e9;
    for (const Eigen::Vector3f& q : models().objects[0].cloud)
      nearest = std::min(nearest, (p.cast<double>() - pose * q.cast<double>()).squaredNorm());
    sum += std::sqrt(nearest);
  }
  return sum / double(c.points.size());
}

double angleBetween(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle();
}

TEST(Refine, BringsAPoseAFewMillimetresOffBackOntoTheSurface) {
  const Case c = offCase();
  ASSERT_GT(c.points.size(), 100u);
  const RefineIndex index(models());
  test::CountingCancel count;
  const Eigen::Isometry3d refined = index.refine(0, c.start, c.points, {}, &count);
  // Back on the surface (the model keeps one point per 5 mm voxel, so point-to-point ICP may
  // slide a flat face by a few millimetres within it), and turned back most of the way.
  const double before = residual(c, c.start), after = residual(c, refined);
  std::cout << "surface residual " << before * 1000 << " mm -> " << after * 1000 << " mm, angle "
            << angleBetween(c.start, c.truth) * 180 / M_PI << " deg -> "
            << angleBetween(refined, c.truth) * 180 / M_PI << " deg\n";
  EXPECT_LT(after, 0.8 * before);
  EXPECT_LT(angleBetween(refined, c.truth), 0.3 * angleBetween(c.start, c.truth));
  EXPECT_GE(count.checks(), 1);
  // No iterations: the pose as given.
  RefineParams none;
  none.iterations = 0;
  EXPECT_TRUE(index.refine(0, c.start, c.points, none).isApprox(c.start));
}

// PCL's ICP cannot be interrupted, so the iterations run in rounds with a check between them:
// a Cancel at any of those checks stops the refinement.
TEST(Refine, ACancelStopsItBetweenRoundsOfIterations) {
  const Case c = offCase();
  const RefineIndex index(models());
  RefineParams many;
  many.iterations = 40;
  many.maxPoints = 100000;
  test::CountingCancel count;
  index.refine(0, c.start, c.points, many, &count);
  ASSERT_GE(count.checks(), 1);
  for (int after = 0; after < count.checks(); ++after) {
    test::CountingCancel stop(after);
    EXPECT_THROW(index.refine(0, c.start, c.points, many, &stop), Cancelled);
  }
}

}  // namespace
}  // namespace gts::detect
