// The detector on real Kinect data: a model trained from milk_color.pcd (an exact crop of the
// milk scene: one training view, its object frame the camera frame, every point of it the
// object) finds the carton in the scene at the identity pose.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "gts/detect/detector.h"
#include "gts/detect/training.h"
#include "gts/io/pcd_io.h"
#include "test_support.h"

namespace gts::detect {
namespace {

TEST(RealKinect, MilkCartonTrainedFromItsCropIsFoundAtTheIdentityPose) {
  const auto sceneFile = test::sharedData("pcl/milk_cartoon_all_small_clorox.pcd");
  const OrganizedCloud scene = readOrganizedPcd(sceneFile);
  const CameraIntrinsics k = intrinsicsFromCloud(scene.xyz, sceneFile);

  // The crop as a training view: its points drawn where the scene's camera sees them.
  const OrganizedCloud crop = readPcdPoints(test::sharedData("pcl/milk_color.pcd"));
  TrainingViewData view;
  view.intrinsics = k;
  view.color = cv::Mat::zeros(scene.xyz.size(), CV_8UC3);
  view.cloud = cv::Mat(scene.xyz.size(), CV_32FC3, cv::Scalar::all(std::nanf("")));
  view.cameraToObject = Eigen::Isometry3d::Identity();
  for (int i = 0; i < crop.xyz.rows; ++i) {
    const cv::Vec3f p = crop.xyz.at<cv::Vec3f>(i, 0);
    const int x = cvRound(k.fx * p[0] / p[2] + k.cx), y = cvRound(k.fy * p[1] / p[2] + k.cy);
    if (x < 0 || y < 0 || x >= view.cloud.cols || y >= view.cloud.rows) continue;
    view.cloud.at<cv::Vec3f>(y, x) = p;
    view.color.at<cv::Vec3b>(y, x) = crop.color.at<cv::Vec3b>(i, 0);
    view.objectIndices.push_back(y * view.cloud.cols + x);
  }
  ASSERT_GT(view.objectIndices.size(), std::size_t(crop.xyz.rows) * 9 / 10);
  ModelSet models;
  models.params = TrainingParams{};
  models.objects.push_back(trainObject(1, "milk", {view}, models.params));

  const Detector detector(models);
  const ViewDetections d = detector.detect({scene.color, scene.xyz, k, std::nullopt});
  const ClusterResult* found = nullptr;
  for (const ClusterResult& c : d.clusters) {
    std::cout << "cluster of " << c.features[0] << " features: " << c.decision.reason;
    for (const CandidateResult& k : c.candidates)
      std::cout << " [ransac " << k.ransac << " sift " << k.verification[0] << " colour "
                << k.verification[1] << " shape " << k.verification[2] << " at "
                << k.pose.translation().norm() * 1000 << " mm]";
    std::cout << "\n";
  }
  for (const ClusterResult& c : d.clusters)
    if (c.decision.declared) {
      EXPECT_EQ(found, nullptr) << "declared twice: the bottles are not milk cartons";
      found = &c;
    }
  ASSERT_NE(found, nullptr) << "the carton was not declared";
  const CandidateResult& c = found->candidates[std::size_t(found->decision.object)];
  const double metres = c.pose.translation().norm();
  const double degrees = Eigen::AngleAxisd(c.pose.linear()).angle() * 180.0 / M_PI;
  std::cout << "milk carton: RANSAC " << c.ransac << " of " << found->features[0]
            << " features, pose off by " << metres * 1000 << " mm and " << degrees << " deg\n";
  EXPECT_LT(metres, 0.01);
  EXPECT_LT(degrees, 3.0);
}

}  // namespace
}  // namespace gts::detect
