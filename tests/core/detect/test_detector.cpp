// The detector facade on generated views: one result per cluster with its candidates' scores,
// metafeatures and decision; a view without table or objects gives nothing and no error.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iostream>

#include <opencv2/core.hpp>

#include "detect_data.h"
#include "gts/common/error.h"
#include "gts/detect/detector.h"
#include "gts/detect/global_verify.h"
#include "gts/detect/run.h"
#include "gts/detect/training.h"
#include "gts/detect/verify.h"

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

// View 0 of the shared dataset as the detector sees it, segmented.
struct SegmentedView {
  decltype(openDataset(std::filesystem::path())) dataset = openDataset(test::smallDetectDataset());
  DetectionView in = detectionInput(*dataset, *dataset->view(0, 0));
  Segmentation seg = segmentTabletop(in);
  ImageMetafeatures image = imageMetafeatures(in.color);
};

// The best candidate's pose is refined by default; without refinement (what training the
// blender asks for, to save the ICP) the scores and decision are the same and the pose is
// RANSAC's.
TEST(Detector, ClusterWithoutRefinementKeepsRansacPoseAndTheSameScores) {
  const Detector detector(models());
  const SegmentedView v;
  const DetectionView& in = v.in;
  const Segmentation& seg = v.seg;
  const ImageMetafeatures& image = v.image;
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

// A cluster is verified again after the turned descriptors and the resting fits, and the
// candidates they left in place keep their earlier scores: every candidate's scores are still
// what verifying its pose afresh gives, with the descriptors of its own orientation.
TEST(Detector, ACandidateVerifiedAgainHasTheScoresItsPoseGives) {
  const Detector detector(models());
  const SegmentedView v;
  const VerifyIndex verifier(models());
  const FeatureParams fp = sampledAs(models().params.features, detector.params().features);
  int checked = 0;
  for (const Cluster& cluster : v.seg.clusters) {
    StageTimes times;
    const ClusterResult r = detector.detectCluster(v.in, cluster, v.image, times);
    const FeatureInput in{v.in.color, v.in.cloud, cluster.mask, v.in.camera};
    const Features color = computeFeatures(Modality::Color, in, fp);
    const Features shape = computeFeatures(Modality::Shape, in, fp);
    for (const CandidateResult& c : r.candidates) {
      const Features sift = c.siftAngle == 0 ? computeFeatures(Modality::Sift, in, fp)
                                             : siftFeaturesAt(in, fp, {c.siftAngle}).front();
      const int object =
          int(std::find_if(models().objects.begin(), models().objects.end(),
                           [&](const TrainedObject& o) { return o.objectId == c.objectId; }) -
              models().objects.begin());
      std::array<int, kModalities> onSurface{};
      EXPECT_EQ(c.verification,
                verifier.verify(object, c.ransacPose, {&sift, &color, &shape},
                                detector.params().pose.eps3d, detector.tolerances(), &onSurface))
          << "object " << c.objectId << " at " << c.siftAngle << " degrees";
      EXPECT_EQ(c.colorOnSurface, onSurface[1]);
      ++checked;
    }
  }
  EXPECT_GT(checked, 0);
}

// Two objects standing together make one cluster; once the first is declared, the rest of the
// cluster (what its posed model does not explain) is the second object, and is declared too.
TEST(Detector, TheRestOfAClusterWithADeclaredObjectIsDetectedAgain) {
  const Detector detector(models());
  const SegmentedView v;
  const DetectionView& in = v.in;
  const Segmentation& seg = v.seg;
  const ImageMetafeatures& image = v.image;
  StageTimes times;
  // Two clusters whose objects are declared on their own, merged as touching objects would be.
  std::vector<std::pair<std::size_t, int>> declared;  // cluster, object
  for (std::size_t i = 0; i < seg.clusters.size(); ++i) {
    const ClusterResult r = detector.detectCluster(in, seg.clusters[i], image, times);
    if (r.decision.declared)
      declared.push_back({i, r.candidates[std::size_t(r.decision.object)].objectId});
  }
  ASSERT_GE(declared.size(), 2u);
  const Cluster& a = seg.clusters[declared[0].first];
  const Cluster& b = seg.clusters[declared[1].first];
  std::vector<int> both = a.pixels;
  both.insert(both.end(), b.pixels.begin(), b.pixels.end());
  const Cluster merged = makeCluster(in, seg.plane, both);
  const ClusterResult first = detector.detectCluster(in, merged, image, times);
  ASSERT_TRUE(first.decision.declared) << first.decision.reason;
  const CandidateResult& f = first.candidates[std::size_t(first.decision.object)];
  const bool firstIsA = f.objectId == declared[0].second;
  ASSERT_TRUE(firstIsA || f.objectId == declared[1].second);
  const int model =
      int(std::find_if(models().objects.begin(), models().objects.end(),
                       [&](const TrainedObject& o) { return o.objectId == f.objectId; }) -
          models().objects.begin());
  const std::vector<Cluster> rest =
      restOfCluster(in, seg.plane, merged, detector.refineIndex(), model, f.pose, {});
  ASSERT_FALSE(rest.empty());
  // The largest part is the other object's cluster, but for its rim.
  const Cluster& other = firstIsA ? b : a;
  EXPECT_GT(cv::countNonZero(rest[0].mask & other.mask), 0.8 * double(other.pixels.size()));
  EXPECT_LT(cv::countNonZero(rest[0].mask & ~other.mask), 0.1 * double(other.pixels.size()));
  const ClusterResult second = detector.detectCluster(in, rest[0], image, times);
  ASSERT_TRUE(second.decision.declared) << second.decision.reason;
  EXPECT_EQ(second.candidates[std::size_t(second.decision.object)].objectId,
            firstIsA ? declared[1].second : declared[0].second);

  // detect() appends the rests of its clusters and names where they came from; with one object
  // per cluster (the paper) it has none.
  const ViewDetections all = detector.detect(in);
  ASSERT_EQ(all.clusters.size(), all.segmentation.clusters.size());
  for (std::size_t i = 0; i < all.clusters.size(); ++i) {
    EXPECT_LT(all.clusters[i].splitFrom, int(i));
    if (all.clusters[i].splitFrom >= 0) {
      EXPECT_TRUE(all.clusters[std::size_t(all.clusters[i].splitFrom)].decision.declared);
    }
  }
  DetectorParams one;
  one.split.maxObjects = 1;
  const ViewDetections unsplit = Detector(models(), one).detect(in);
  for (const ClusterResult& r : unsplit.clusters)
    EXPECT_EQ(r.splitFrom, -1);
  EXPECT_EQ(unsplit.clusters.size(), seg.clusters.size());
}

// FLANN's randomised kd-trees draw from the thread's OpenCV RNG and std::rand: the detector's
// results depended on what had been drawn before it was built (a test's outcome changed with
// the tests run before it).
TEST(Detector, TheSameViewGivesTheSameResultsWhateverWasDrawnBefore) {
  const auto d = openDataset(test::smallDetectDataset());
  const auto view = d->view(0, 1);
  const DetectionView in = detectionInput(*d, *view);
  auto run = [&](int draws) {
    for (int i = 0; i < draws; ++i)
      (void)cv::theRNG().next(), (void)std::rand();
    const Detector detector(models());
    std::vector<std::pair<int, int>> out;  // per candidate: object, RANSAC score
    for (const ClusterResult& r : detector.detect(in).clusters)
      for (const CandidateResult& c : r.candidates)
        out.push_back({c.objectId, c.ransac});
    return out;
  };
  const auto first = run(0);
  ASSERT_FALSE(first.empty());
  EXPECT_EQ(run(1), first);
  EXPECT_EQ(run(1000), first);
}

// With the global verification the view's solution decides every cluster that has a candidate
// to render: what it keeps is declared, what it leaves out is not.
TEST(Detector, TheGlobalVerificationDecidesTheView) {
  const auto d = openDataset(test::smallDetectDataset());
  const auto view = d->view(0, 0);
  const DetectionView in = detectionInput(*d, *view);
  DetectorParams p;
  p.verify.method = VerifyMethod::Mcts;
  Detector detector(models(), p);
  EXPECT_THROW(detector.detect(in), Error) << "no meshes to render";
  detector.setMeshes([&](int id) { return d->mesh(id); });
  const ViewDetections r = detector.detect(in);
  ASSERT_TRUE(r.verification.ran);
  ASSERT_EQ(r.verification.solution.size(), r.clusters.size());
  EXPECT_GT(r.verification.evaluations, 1);
  int kept = 0;
  for (std::size_t i = 0; i < r.clusters.size(); ++i) {
    const ClusterResult& c = r.clusters[i];
    const int chosen = r.verification.solution[i];
    if (chosen >= 0) {
      ++kept;
      EXPECT_TRUE(c.decision.declared);
      EXPECT_EQ(c.decision.object, chosen);
      EXPECT_EQ(c.decision.rule, Rule::VerificationKept);
    } else {
      EXPECT_FALSE(c.decision.declared && c.decision.rule == Rule::VerificationKept);
      EXPECT_NE(c.decision.rule, Rule::VerificationKept);
    }
  }
  EXPECT_GT(kept, 0);
  // The same view, the same solution.
  EXPECT_EQ(detector.detect(in).verification.solution, r.verification.solution);
}

// A high blended score is no licence: the ranking SVM's scores are no probabilities, and a
// hypothesis the depth contradicts is left out however high it ranks (the augmentation once took
// the logistic of the blended score for a confidence and added every one of them back).
TEST(Detector, TheVerificationLeavesOutAHighlyBlendedHypothesisTheDepthContradicts) {
  const auto d = openDataset(test::smallDetectDataset());
  const DetectionView in = detectionInput(*d, *d->view(0, 0));
  const Detector rules(models());
  ViewDetections r = rules.detect(in);
  int moved = -1;
  for (std::size_t c = 0; c < r.clusters.size() && moved < 0; ++c)
    if (r.clusters[c].decision.declared) moved = int(c);
  ASSERT_GE(moved, 0);
  for (ClusterResult& c : r.clusters)
    for (CandidateResult& k : c.candidates)
      k.blended = 10;
  // The declared candidate of one cluster, a tenth nearer the camera than the sensor saw it (the
  // same pixels, 7-9 cm off in depth); its colour check still passes, its other scores are low
  // (so that its own confidence is no reason to add it back).
  ClusterResult& off = r.clusters[std::size_t(moved)];
  CandidateResult& wrong = off.candidates[std::size_t(off.decision.object)];
  wrong.pose.translation() *= 0.9;
  wrong.verification[0] = wrong.verification[2] = 0;
  for (std::size_t k = 0; k < off.candidates.size(); ++k)
    if (int(k) != off.decision.object) off.candidates[k].verification = {};  // no alternative
  GlobalVerifyParams p;
  p.method = VerifyMethod::Mcts;
  p.minColorRatio = rules.params().rules.rColor;
  const GlobalVerifier verifier(
      models(), [&](int id) { return d->mesh(id); }, p);
  verifier.verify(in, r);
  ASSERT_TRUE(r.verification.ran);
  EXPECT_EQ(r.verification.solution[std::size_t(moved)], -1);
  EXPECT_FALSE(off.decision.declared);
  EXPECT_EQ(off.decision.rule, Rule::VerificationLeftOut);
}

TEST(Detector, VerifyingOnlyTheDeclaredClustersNeverDeclaresWhatTheRulesRejected) {
  const auto d = openDataset(test::smallDetectDataset());
  for (std::size_t v = 0; v < 2; ++v) {
    const DetectionView in = detectionInput(*d, *d->view(0, v));
    const ViewDetections rules = Detector(models()).detect(in);
    DetectorParams p;
    p.verify.method = VerifyMethod::Mcts;
    p.verify.declaredOnly = true;
    Detector detector(models(), p);
    detector.setMeshes([&](int id) { return d->mesh(id); });
    const ViewDetections r = detector.detect(in);
    ASSERT_TRUE(r.verification.ran);
    ASSERT_EQ(r.clusters.size(), rules.clusters.size());
    for (std::size_t c = 0; c < r.clusters.size(); ++c)
      if (!rules.clusters[c].decision.declared) {
        EXPECT_FALSE(r.clusters[c].decision.declared) << "view " << v << " cluster " << c;
        EXPECT_EQ(r.verification.solution[c], -1);
      }
  }
}

TEST(Detector, WithPhysicsTheKeptHypothesesRestOnTheTable) {
  const auto d = openDataset(test::smallDetectDataset());
  const DetectionView in = detectionInput(*d, *d->view(0, 0));
  DetectorParams p;
  p.verify.method = VerifyMethod::Mcts;
  Detector still(models(), p);
  still.setMeshes([&](int id) { return d->mesh(id); });
  p.verify.physics = true;
  Detector settled(models(), p);
  settled.setMeshes([&](int id) { return d->mesh(id); });
  const ViewDetections before = still.detect(in), after = settled.detect(in);
  ASSERT_TRUE(after.verification.ran);
  EXPECT_TRUE(after.verification.physics);
  EXPECT_FALSE(before.verification.physics);
  EXPECT_GT(after.verification.simulations, 0);
  ASSERT_TRUE(after.segmentation.hasPlane);
  const Eigen::Vector4d plane = after.segmentation.plane;
  const double side = plane[3] >= 0 ? 1 : -1;  // the camera's side of the table is positive
  int kept = 0;
  for (std::size_t i = 0; i < after.clusters.size(); ++i) {
    if (after.verification.solution[i] < 0) continue;
    const CandidateResult& c =
        after.clusters[i].candidates[std::size_t(after.verification.solution[i])];
    const auto mesh = d->mesh(c.objectId);
    double lowest = INFINITY;
    for (const Eigen::Vector3f& v : mesh->vertices)
      lowest = std::min(lowest, side * (plane.head<3>().dot(c.pose * v.cast<double>()) + plane[3]) /
                                    plane.head<3>().norm());
    // Resting on the table: neither floating nor sunk into it (the sensor's noise and the
    // collision margins allow a few millimetres).
    EXPECT_NEAR(lowest, 0.0, 0.004) << "cluster " << i << " object " << c.objectId;
    ++kept;
    // and near where the detection without physics put it
    if (before.verification.solution[i] == after.verification.solution[i]) {
      const CandidateResult& b =
          before.clusters[i].candidates[std::size_t(before.verification.solution[i])];
      EXPECT_LT((b.pose.translation() - c.pose.translation()).norm(), 0.01);
    }
  }
  EXPECT_GT(kept, 0);
  EXPECT_EQ(settled.detect(in).verification.solution, after.verification.solution);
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
  const DetectionView in = detectionInput(*d, *view);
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
