// The detector facade on generated views: one result per cluster with its candidates' scores,
// metafeatures and decision; a view without table or objects gives nothing and no error.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "detect_data.h"
#include "gts/detect/detector.h"
#include "gts/detect/training.h"

namespace gts::detect {
namespace {

const ModelSet& models() {
  return test::smallDetectModels();
}

TEST(Detector, EveryClusterGetsItsCandidatesScoresAndADecision) {
  const auto d = openDataset(test::smallDetectDataset());
  const Detector detector(models());
  for (float t : detector.tolerances())
    EXPECT_GT(t, 0.f);
  const auto view = d->view(0, 0);
  const Eigen::Vector3d g = view->cameraToScene->linear().transpose() * *d->gravity;
  const ViewDetections r = detector.detect({view->color, view->cloud, view->intrinsics, g});
  ASSERT_TRUE(r.segmentation.hasPlane);
  ASSERT_EQ(r.clusters.size(), r.segmentation.clusters.size());
  ASSERT_FALSE(r.clusters.empty());
  for (const ClusterResult& c : r.clusters) {
    EXPECT_GT(c.features[0], 0);
    for (std::size_t i = 1; i < c.candidates.size(); ++i)
      EXPECT_GE(c.candidates[i - 1].ransac, c.candidates[i].ransac);
    for (const CandidateResult& k : c.candidates) {
      EXPECT_GE(k.metafeatures[0], 0.0);
      EXPECT_LE(k.metafeatures[0], 1.0);
      EXPECT_GT(k.metafeatures[2], 0.0) << "visible ratio";
    }
    EXPECT_FALSE(c.decision.reason.empty());
    EXPECT_EQ(c.decision.declared, c.decision.rule == Rule::Declared);
  }
  EXPECT_GT(r.times.total, 0.0);
  const auto hyps = toHypotheses(r, 1, 0);
  for (const Hypothesis& h : hyps) {
    EXPECT_EQ(h.source, HypothesisSource::BuiltIn);
    EXPECT_EQ(h.metafeatures.size(), std::size_t(kMetafeatures));
    EXPECT_TRUE(h.pose.matrix().allFinite());
  }
}

// The best candidate's pose is refined by default; without refinement (what training the
// blender asks for, to save the ICP) the scores and decision are the same and the pose is
// RANSAC's.
TEST(Detector, ClusterWithoutRefinementKeepsRansacPoseAndTheSameScores) {
  const auto d = openDataset(test::smallDetectDataset());
  const Detector detector(models());
  const auto view = d->view(0, 0);
  const Eigen::Vector3d g = view->cameraToScene->linear().transpose() * *d->gravity;
  const DetectionView in{view->color, view->cloud, view->intrinsics, g};
  const Segmentation seg = segmentTabletop(in, detector.params().segment);
  const ImageMetafeatures image = imageMetafeatures(in.color);
  int refined = 0;
  for (const Cluster& cluster : seg.clusters) {
    StageTimes times;
    const ClusterResult a = detector.detectCluster(in, cluster, image, times);
    const ClusterResult b =
        detector.detectCluster(in, cluster, image, times, nullptr, Detector::Refine::No);
    ASSERT_EQ(a.candidates.size(), b.candidates.size());
    EXPECT_EQ(a.decision.object, b.decision.object);
    for (std::size_t i = 0; i < a.candidates.size(); ++i) {
      EXPECT_EQ(a.candidates[i].verification, b.candidates[i].verification);
      EXPECT_TRUE(b.candidates[i].pose.isApprox(b.candidates[i].ransacPose));
    }
    if (a.decision.object >= 0)
      refined += !a.candidates[std::size_t(a.decision.object)].pose.isApprox(
          a.candidates[std::size_t(a.decision.object)].ransacPose);
  }
  EXPECT_GT(refined, 0) << "no best pose was refined by default";
}

TEST(Detector, AViewWithoutTableOrObjectsGivesNothing) {
  const Detector detector(models());
  const CameraIntrinsics k{};
  const cv::Mat color(k.height, k.width, CV_8UC3, cv::Scalar(90, 90, 90));
  const cv::Mat none(k.height, k.width, CV_32FC3, cv::Scalar::all(std::nanf("")));
  const ViewDetections r = detector.detect({color, none, k, std::nullopt});
  EXPECT_FALSE(r.segmentation.hasPlane);
  EXPECT_TRUE(r.clusters.empty());
  EXPECT_TRUE(toHypotheses(r, 1, 1).empty());
}

TEST(Detector, CancelStopsAViewWithin200ms) {
  const auto d = openDataset(test::smallDetectDataset());
  const Detector detector(models());
  const auto view = d->view(0, 1);
  const Eigen::Vector3d g = view->cameraToScene->linear().transpose() * *d->gravity;
  const DetectionView in{view->color, view->cloud, view->intrinsics, g};
  // Not cancelled: every stage asks often enough that a Cancel would wait less than 200 ms.
  test::CountingCancel watch;
  const ViewDetections full = detector.detect(in, &watch);
  const int checks = watch.checks();
  watch.cancelled();  // the time from the last check to the end counts too
  std::cout << "segmentation " << full.times.segmentation << " s, features " << full.times.features
            << " s, pose " << full.times.pose << " s, verification " << full.times.verification
            << " s; " << checks << " checks, longest gap " << watch.longestGap() << " s\n";
  ASSERT_FALSE(full.clusters.empty());
  EXPECT_GT(checks, int(full.clusters.size()));
  // The 200 ms is the release build's promise; a sanitizer runs the same code 3-5 times slower.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
  EXPECT_LT(watch.longestGap(), 1.0);
#else
  EXPECT_LT(watch.longestGap(), 0.2);
#endif
  // Cancelled part way, at every point it checks: the view stops there.
  for (int after : {0, 1, 3, checks / 2, checks - 1}) {
    test::CountingCancel stop(after);
    EXPECT_THROW(detector.detect(in, &stop), Cancelled) << "after " << after << " checks";
  }
}

}  // namespace
}  // namespace gts::detect
