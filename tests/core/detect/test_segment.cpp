// Tabletop segmentation on the real Kinect scene and on generated views: the supporting plane,
// one cluster per standing object near the camera, nothing where there is no table or object.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "detect_data.h"
#include "gts/detect/segment.h"
#include "gts/io/pcd_io.h"

namespace gts::detect {
namespace {

DetectionView realMilkScene() {
  const auto file = test::sharedData("pcl/milk_cartoon_all_small_clorox.pcd");
  const OrganizedCloud c = readOrganizedPcd(file);
  return {c.color, c.xyz, intrinsicsFromCloud(c.xyz, file), std::nullopt};
}

TEST(Segment, RealKinectSceneFloorAndTheObjectsStandingOnIt) {
  const DetectionView v = realMilkScene();
  const Segmentation s = segmentTabletop(v);
  ASSERT_TRUE(s.hasPlane);
  // The floor: the camera looks down at it from about 46 cm.
  EXPECT_NEAR(s.plane[3], 0.46, 0.03);
  EXPECT_GT(s.planeInliers, 100000);
  if (const char* out = std::getenv("GTS_SEGMENT_PNG")) {
    cv::Mat img = v.color.clone();
    const cv::Scalar colors[] = {{0, 0, 255}, {0, 255, 0}, {255, 0, 0}, {0, 255, 255}};
    for (std::size_t i = 0; i < s.clusters.size(); ++i)
      img.setTo(colors[i % 4], s.clusters[i].mask);
    cv::imwrite(out, img);
  }
  // Three objects stand on the floor within 80 cm (the carton, the two bottles; the handle of
  // one is a part of its own beyond the clustering distance, joined to it). The chairs' wheels
  // 1.65 m away are dropped. A fourth bottle at the bottom edge is nearer than the sensor's
  // range: it has no depth, so no cluster.
  ASSERT_EQ(s.clusters.size(), 3u);
  EXPECT_GE(s.droppedClusters, 2);
  for (const Cluster& c : s.clusters) {
    EXPECT_LT(c.centroid.norm(), 0.85f);
    EXPECT_GT(c.height, 0.18f);
    EXPECT_LT(c.height, 0.3f);
    EXPECT_GT(c.pixels.size(), 9000u);
  }
  const cv::Mat bottom = v.cloud(cv::Rect(40, 400, 150, 80));
  int withDepth = 0;
  for (int y = 0; y < bottom.rows; ++y)
    for (int x = 0; x < bottom.cols; ++x)
      withDepth += std::isfinite(bottom.at<cv::Vec3f>(y, x)[2]);
  EXPECT_LT(withDepth, int(bottom.total()) / 10);

  // The milk carton (milk_color.pcd is an exact crop of this scene) is one cluster.
  const auto crop = test::sharedData("pcl/milk_color.pcd");
  const OrganizedCloud milk = readPcdPoints(crop);
  std::vector<int> hits(s.clusters.size(), 0);
  for (int i = 0; i < milk.xyz.rows; ++i) {
    const cv::Vec3f p = milk.xyz.at<cv::Vec3f>(i, 0);
    const int x = cvRound(v.camera.fx * p[0] / p[2] + v.camera.cx);
    const int y = cvRound(v.camera.fy * p[1] / p[2] + v.camera.cy);
    if (x < 0 || y < 0 || x >= v.cloud.cols || y >= v.cloud.rows) continue;
    for (std::size_t c = 0; c < s.clusters.size(); ++c)
      hits[c] += s.clusters[c].mask.at<uchar>(y, x) != 0;
  }
  EXPECT_GT(*std::max_element(hits.begin(), hits.end()), milk.xyz.rows * 9 / 10);
}

TEST(Segment, NoTableOrNoObjectsGiveNoClustersAndNoError) {
  const DetectionView real = realMilkScene();
  // Nothing measured at all.
  cv::Mat none(real.cloud.size(), CV_32FC3, cv::Scalar::all(std::nanf("")));
  Segmentation s = segmentTabletop({real.color, none, real.camera, std::nullopt});
  EXPECT_FALSE(s.hasPlane);
  EXPECT_TRUE(s.clusters.empty());
  // A bare plane: the plane, no clusters.
  cv::Mat plane(real.cloud.size(), CV_32FC3);
  for (int y = 0; y < plane.rows; ++y)
    for (int x = 0; x < plane.cols; ++x) {
      const float rx = float((x - real.camera.cx) / real.camera.fx);
      const float ry = float((y - real.camera.cy) / real.camera.fy);
      const float z = 0.5f / (0.8f * ry + 0.6f * 1.0f);  // n = (0, 0.8, 0.6), 0.5 m away
      plane.at<cv::Vec3f>(y, x) =
          z > 0 && z < 4 ? cv::Vec3f(rx * z, ry * z, z) : cv::Vec3f::all(std::nanf(""));
    }
  s = segmentTabletop({real.color, plane, real.camera, std::nullopt});
  EXPECT_TRUE(s.hasPlane);
  EXPECT_TRUE(s.clusters.empty());

  // The top of a box whose foot is hidden (behind a nearer object): 6 cm above the plane, over
  // no standing part. It is an object, and a cluster (it was dropped as a floating part).
  const cv::Rect top(300, 200, 40, 60);
  for (int y = top.y; y < top.br().y; ++y)
    for (int x = top.x; x < top.br().x; ++x)
      plane.at<cv::Vec3f>(y, x) += 0.06f * cv::Vec3f(0, -0.8f, -0.6f);
  s = segmentTabletop({real.color, plane, real.camera, std::nullopt});
  ASSERT_EQ(s.clusters.size(), 1u);
  EXPECT_EQ(s.clusters[0].pixels.size(), std::size_t(top.area()));
  EXPECT_NEAR(s.clusters[0].height, 0.06, 0.005);
}

// The clustering itself asks for a Cancel as it grows its clusters (PCL's clustering call could
// not be interrupted and on a loaded machine kept a Cancel waiting a quarter of a second), and
// stops at whichever check it is told to.
TEST(Segment, ClusteringAsksForACancelAsItGrows) {
  const DetectionView v = realMilkScene();
  SegmentParams p;
  p.clusterVoxel = 0.002;  // more voxels, so more checks on this one scene
  test::CountingCancel count;
  const Segmentation s = segmentTabletop(v, p, &count);
  ASSERT_EQ(s.clusters.size(), 3u);
  // Up to one check per plane searched, one before and one after the clustering: the rest are
  // the clustering's own.
  EXPECT_GT(count.checks(), p.maxPlanes + 2 + 2);
  for (int after = 0; after < count.checks(); ++after) {
    test::CountingCancel stop(after);
    EXPECT_THROW(segmentTabletop(v, p, &stop), Cancelled) << "after " << after << " checks";
  }
}

TEST(Segment, GeneratedViewsWithGravityOneClusterPerStandingObject) {
  const auto d = openDataset(test::smallDetectDataset());
  ASSERT_TRUE(d->gravity);
  int objects = 0, found = 0;
  for (std::size_t vi = 0; vi < d->scenes()[0].views.size(); ++vi) {
    const auto view = d->view(0, vi);
    ASSERT_TRUE(view->cameraToScene);
    const Eigen::Vector3d g = view->cameraToScene->linear().transpose() * *d->gravity;
    const Segmentation s = segmentTabletop({view->color, view->cloud, view->intrinsics, g});
    ASSERT_TRUE(s.hasPlane);
    if (const char* out = std::getenv("GTS_SEGMENT_PNG")) {
      cv::Mat img = view->color.clone();
      for (std::size_t i = 0; i < s.clusters.size(); ++i)
        img.setTo(cv::Scalar(60 * double(i % 4), 255 - 60 * double(i % 4), 255),
                  s.clusters[i].mask);
      cv::imwrite(std::string(out) + "." + std::to_string(vi) + ".png", img);
      std::cout << "view " << vi << ": " << s.clusters.size() << " clusters, " << s.droppedClusters
                << " dropped, plane " << s.plane.transpose() << "\n";
    }
    // Up in the camera frame is against gravity.
    EXPECT_GT(-s.plane.head<3>().dot(g), 0.95);
    for (const GtInstance& gt : view->instances) {
      if (!gt.visibleFraction || *gt.visibleFraction < 0.5) continue;
      ++objects;
      // The centre of the instance's mesh projects into one cluster's mask.
      const auto mesh = d->mesh(gt.objectId);
      Eigen::Vector3d centre = Eigen::Vector3d::Zero();
      for (const Eigen::Vector3f& p : mesh->vertices)
        centre += p.cast<double>();
      const Eigen::Vector3d c = gt.pose * (centre / double(mesh->vertices.size()));
      const int x = cvRound(view->intrinsics.fx * c.x() / c.z() + view->intrinsics.cx);
      const int y = cvRound(view->intrinsics.fy * c.y() / c.z() + view->intrinsics.cy);
      for (const Cluster& cl : s.clusters)
        if (x >= 0 && y >= 0 && x < cl.mask.cols && y < cl.mask.rows && cl.mask.at<uchar>(y, x)) {
          ++found;
          break;
        }
    }
  }
  ASSERT_GT(objects, 3);
  EXPECT_GE(found, objects * 8 / 10) << found << " of " << objects;
}

}  // namespace
}  // namespace gts::detect
