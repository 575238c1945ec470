// The generator's default sensor against a real Kinect: the floor of the real milk scene
// (../shared/data/pcl), measured with the same tool as `gtstudio-cli sensor-stats`, and the
// same floor plane rendered through the sensor model with the same camera. Per 10 cm depth bin
// the synthetic residual must be within a band of the real one, the depth step near 1 m the
// same, and missing depth must come in clusters and projector shadows, not specks.
#include <gtest/gtest.h>

#include <cmath>
#include <iomanip>
#include <iostream>

#include <opencv2/core.hpp>

#include "gts/eval/sensor_stats.h"
#include "gts/io/pcd_io.h"
#include "gts/synth/sensor_model.h"
#include "test_support.h"

namespace gts::synth {
namespace {

// A clean render of the plane n.p + d = 0 seen by camera k: its depth, normal and a grey albedo.
RenderOutput renderPlane(const Eigen::Vector4d& plane, const CameraIntrinsics& k, int w, int h,
                         unsigned char grey) {
  RenderOutput r;
  r.depth = cv::Mat(h, w, CV_32F, cv::Scalar(0));
  r.normals = cv::Mat(h, w, CV_32FC3, cv::Scalar(0, 0, 0));
  r.color = cv::Mat(h, w, CV_8UC3, cv::Scalar(0, 0, 0));
  r.instanceId = cv::Mat(h, w, CV_32S, cv::Scalar(-1));
  const Eigen::Vector3d n = plane.head<3>();
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const Eigen::Vector3d ray((x - k.cx) / k.fx, (y - k.cy) / k.fy, 1.0);
      const double along = n.dot(ray);
      if (std::fabs(along) < 1e-9) continue;
      const double t = -plane[3] / along;  // z of the hit, since ray.z() == 1
      if (t <= 0 || t > 8.0) continue;
      r.depth.at<float>(y, x) = float(t);
      r.normals.at<cv::Vec3f>(y, x) = cv::Vec3f(float(n.x()), float(n.y()), float(n.z()));
      r.color.at<cv::Vec3b>(y, x) = cv::Vec3b(grey, grey, grey);
      r.instanceId.at<int>(y, x) = 0;
    }
  return r;
}

struct Real {
  OrganizedCloud cloud;
  CameraIntrinsics k;
  SensorStats stats;
};

const Real& realMilkScene() {
  static const Real real = [] {
    Real r;
    const auto file = test::sharedData("pcl/milk_cartoon_all_small_clorox.pcd");
    r.cloud = readOrganizedPcd(file);
    r.k = intrinsicsFromCloud(r.cloud.xyz, file);
    r.stats = measureSensor(r.cloud.xyz, file.string());
    return r;
  }();
  return real;
}

TEST(SensorCalibration, RealFloorAndSyntheticFloorAgreePerDepthBin) {
  const Real& real = realMilkScene();
  const int w = real.cloud.xyz.cols, h = real.cloud.xyz.rows;
  const RenderOutput clean = renderPlane(real.stats.plane, real.k, w, h, 150);
  Rng rng(7);
  const cv::Mat depth = simulateDepth(clean, real.k, SensorModel::kinect(), rng);
  const SensorStats synth = measureSensor(cloudFromDepth(depth, real.k), "synthetic floor");

  std::cout << "  depth bin   real RMS   synthetic RMS  (about the plane, mm)\n";
  int compared = 0;
  for (std::size_t b = 0; b < real.stats.bins.size() && b < synth.bins.size(); ++b) {
    const DepthBinStats& r = real.stats.bins[b];
    const DepthBinStats& s = synth.bins[b];
    // Bins with few real points (the floor's far edge) say little.
    if (r.points < 2000 || s.points < 2000) continue;
    std::cout << "  " << std::fixed << std::setprecision(1) << r.zMin << "-" << r.zMax << " m  "
              << std::setprecision(2) << std::setw(8) << r.rms() * 1000 << "   " << std::setw(8)
              << s.rms() * 1000 << "\n";
    EXPECT_GT(s.rms(), 0.75 * r.rms()) << "bin " << r.zMin << " m";
    EXPECT_LT(s.rms(), 1.3 * r.rms()) << "bin " << r.zMin << " m";
    ++compared;
  }
  EXPECT_GE(compared, 10);
  ASSERT_TRUE(real.stats.depthStepNear1m && synth.depthStepNear1m);
  EXPECT_NEAR(*synth.depthStepNear1m, *real.stats.depthStepNear1m, 0.15e-3);
}

TEST(SensorCalibration, MissingDepthComesInClustersAndShadowsNotSpecks) {
  const Real& real = realMilkScene();
  EXPECT_LT(real.stats.missing.inSpecks, real.stats.missing.missing / 50);
  // A box 40 cm in front of a wall at 1.2 m: the projector's shadow lies left of the box, as
  // wide as the disparity step (fx * baseline * (1/0.8 - 1/1.2) = 16 px at fx 525).
  const CameraIntrinsics& k = real.k;
  RenderOutput clean = renderPlane(Eigen::Vector4d(0, 0, -1, 1.2), k, 640, 480, 150);
  const cv::Rect box(280, 180, 120, 120);
  clean.depth(box).setTo(0.8f);
  Rng rng(3);
  const SensorModel kinect = SensorModel::kinect();
  const cv::Mat depth = simulateDepth(clean, k, kinect, rng);
  const int shadowPx = int(kinect.baseline * k.fx * (1 / 0.8 - 1 / 1.2));
  int leftMissing = 0, rightMissing = 0;
  for (int y = box.y + 10; y < box.y + box.height - 10; ++y)
    for (int i = 2; i < shadowPx - 1; ++i) {
      leftMissing += depth.at<float>(y, box.x - i) == 0.f;
      rightMissing += depth.at<float>(y, box.x + box.width + i) == 0.f;
    }
  const int strip = (box.height - 20) * (shadowPx - 3);
  EXPECT_GT(leftMissing, strip * 9 / 10);
  EXPECT_LT(rightMissing, strip / 10);

  const SensorStats s = measureSensor(cloudFromDepth(depth, k), "synthetic wall");
  EXPECT_LT(s.missing.inSpecks, s.missing.missing / 50);
  EXPECT_GT(s.missing.atDepthEdges, s.missing.missing / 2);
}

TEST(SensorCalibration, DarkSurfacesLoseMoreDepthThanBrightOnes) {
  const CameraIntrinsics k = realMilkScene().k;
  const SensorModel kinect = SensorModel::kinect();
  auto missingShare = [&](unsigned char grey) {
    const RenderOutput clean = renderPlane(Eigen::Vector4d(0, 0, -1, 1.0), k, 640, 480, grey);
    Rng rng(5);
    const cv::Mat depth = simulateDepth(clean, k, kinect, rng);
    return 1.0 - double(cv::countNonZero(depth)) / double(depth.total());
  };
  const double bright = missingShare(200), dark = missingShare(10);
  EXPECT_LT(bright, 0.02);
  EXPECT_GT(dark, 5 * bright);
}

TEST(SensorCalibration, CleanModelKeepsExactGeometry) {
  const CameraIntrinsics k = realMilkScene().k;
  const RenderOutput clean = renderPlane(Eigen::Vector4d(0, 0.6, -0.8, 1.0), k, 640, 480, 10);
  Rng rng(1);
  const cv::Mat depth = simulateDepth(clean, k, SensorModel::clean(), rng);
  EXPECT_EQ(cv::countNonZero(depth), cv::countNonZero(clean.depth));
  cv::Mat diff;
  cv::absdiff(depth, clean.depth, diff);
  double maxDiff = 0;
  cv::minMaxLoc(diff, nullptr, &maxDiff);
  EXPECT_LT(maxDiff, 1e-6);
}

}  // namespace
}  // namespace gts::synth
