// The detector facade on generated views: one result per cluster with its candidates' scores,
// metafeatures and decision; a view without table or objects gives nothing and no error.
#include <gtest/gtest.h>

#include <cmath>

#include "detect_data.h"
#include "gts/detect/detector.h"
#include "gts/detect/training.h"

namespace gts::detect {
namespace {

const ModelSet& models() {
  static const ModelSet m = [] {
    const auto d = openDataset(test::smallDetectDataset());
    NullProgress progress;
    return trainModels(*d, {}, progress).models;
  }();
  return m;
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

}  // namespace
}  // namespace gts::detect
