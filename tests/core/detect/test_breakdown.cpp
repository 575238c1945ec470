// A detection run over several views (detectViews) and its files: the results CSV and the
// breakdown JSON read back to the same clusters, masks, candidates, inliers and decisions.
#include <gtest/gtest.h>

#include <cmath>

#include <fstream>

#include <opencv2/core.hpp>

#include "detect_data.h"
#include "gts/detect/breakdown.h"
#include "gts/detect/run.h"
#include "gts/io/bop_results.h"

namespace gts::detect {
namespace {

std::vector<ViewIndex> allViews(const Dataset& d) {
  std::vector<ViewIndex> v;
  for (std::size_t s = 0; s < d.scenes().size(); ++s)
    for (std::size_t i = 0; i < d.scenes()[s].views.size(); ++i)
      v.push_back({s, i});
  return v;
}

TEST(DetectViews, EveryViewArrivesOnceAndInliersLieOnTheirPose) {
  const auto d = openDataset(test::smallDetectDataset());
  const Detector detector(test::smallDetectModels());
  NullProgress progress;
  std::map<std::pair<int, int>, ViewDetections> got;
  const DetectViewsResult r =
      detectViews(*d, detector, allViews(*d), progress,
                  [&](const ViewIndex&, int scene, int view, ViewDetections&& v) {
                    EXPECT_FALSE(got.count({scene, view})) << "a view arrived twice";
                    got[{scene, view}] = std::move(v);
                  });
  EXPECT_EQ(r.done, int(d->viewCount()));
  EXPECT_TRUE(r.failures.empty());
  EXPECT_FALSE(r.cancelled);
  ASSERT_EQ(got.size(), d->viewCount());
  int withInliers = 0;
  for (const auto& [key, v] : got)
    for (const ClusterResult& c : v.clusters)
      for (const CandidateResult& k : c.candidates) {
        if (std::isfinite(k.fitExplained)) {
          // Posed by its resting fit: RANSAC's inliers were of another pose.
          EXPECT_TRUE(k.inliers.empty());
          continue;
        }
        EXPECT_GE(int(k.inliers.size()), k.ransac) << "every inlier the score counts is kept";
        withInliers += !k.inliers.empty();
        for (const Correspondence& x : k.inliers) {
          // A RANSAC inlier: the model point, posed by RANSAC, lands within eps3d of the test
          // point, which is the cloud's point at the feature's pixel.
          EXPECT_LT((k.ransacPose * x.model.cast<double>() - x.test.cast<double>()).norm(),
                    detector.params().pose.eps3d + 1e-6);
          EXPECT_GE(x.pixel.x(), 0);
          EXPECT_GE(x.pixel.y(), 0);
        }
      }
  EXPECT_GT(withInliers, 0);
}

TEST(DetectViews, CancelIsReportedNotThrown) {
  const auto d = openDataset(test::smallDetectDataset());
  const Detector detector(test::smallDetectModels());
  test::CountingCancel cancel(3);
  int views = 0;
  const DetectViewsResult r =
      detectViews(*d, detector, allViews(*d), cancel,
                  [&](const ViewIndex&, int, int, ViewDetections&&) { ++views; });
  EXPECT_TRUE(r.cancelled);
  EXPECT_EQ(r.done, views);
  EXPECT_LT(views, int(d->viewCount()));
}

TEST(DetectionRun, TheBreakdownReadsBackAsItWasWritten) {
  const auto d = openDataset(test::smallDetectDataset());
  const Detector detector(test::smallDetectModels());
  DetectionRun run;
  run.models = "models";
  run.dataset = test::smallDetectDataset().string();
  run.tolerances = {0.5, 3.25, 0.125};
  NullProgress progress;
  detectViews(*d, detector, allViews(*d), progress,
              [&](const ViewIndex&, int scene, int view, ViewDetections&& v) {
                run.views[{scene, view}] = std::make_shared<const ViewDetections>(std::move(v));
              });
  // A rest of a cluster names the cluster it was split from.
  for (auto& [key, v] : run.views)
    if (v->clusters.size() >= 2) {
      auto split = std::make_shared<ViewDetections>(*v);
      split->clusters[1].splitFrom = 0;
      // And a verified view: its solution, reward and effort read back.
      split->verification.ran = true;
      split->verification.reward = 1234.5;
      split->verification.iterations = 300;
      split->verification.evaluations = 420;
      split->verification.seconds = 0.25;
      split->verification.physics = true;
      split->verification.simulations = 17;
      split->verification.solution.assign(split->clusters.size(), -1);
      split->verification.solution[0] = 0;
      split->clusters[0].decision.rule = Rule::VerificationKept;
      // A candidate whose SIFT matched turned a quarter.
      if (!split->clusters[0].candidates.empty()) split->clusters[0].candidates[0].siftAngle = 90;
      v = split;
      break;
    }
  const auto dir = test::freshDir("breakdown_roundtrip");
  const auto csv = dir / "run.csv";
  writeDetectionRun(csv, run);
  const DetectionRun back = readDetectionBreakdown(breakdownFileOf(csv));
  EXPECT_EQ(back.models, "models");
  EXPECT_EQ(back.tolerances, run.tolerances);
  ASSERT_EQ(back.views.size(), run.views.size());
  for (const auto& [key, v] : run.views) {
    const ViewDetections& w = *back.views.at(key);
    EXPECT_EQ(w.segmentation.hasPlane, v->segmentation.hasPlane);
    EXPECT_TRUE(w.segmentation.plane.isApprox(v->segmentation.plane, 1e-9));
    ASSERT_EQ(w.clusters.size(), v->clusters.size());
    EXPECT_EQ(w.verification.ran, v->verification.ran);
    EXPECT_EQ(w.verification.solution, v->verification.solution);
    EXPECT_EQ(w.verification.reward, v->verification.reward);
    EXPECT_EQ(w.verification.physics, v->verification.physics);
    EXPECT_EQ(w.verification.simulations, v->verification.simulations);
    EXPECT_EQ(w.verification.iterations, v->verification.iterations);
    EXPECT_EQ(w.verification.evaluations, v->verification.evaluations);
    for (std::size_t c = 0; c < v->clusters.size(); ++c) {
      const Cluster& a = v->segmentation.clusters[c];
      const Cluster& b = w.segmentation.clusters[c];
      EXPECT_EQ(cv::countNonZero(a.mask != b.mask), 0) << "the cluster's mask";
      EXPECT_EQ(int(b.pixels.size()), cv::countNonZero(a.mask));
      const ClusterResult& x = v->clusters[c];
      const ClusterResult& y = w.clusters[c];
      EXPECT_EQ(y.features, x.features);
      EXPECT_EQ(y.decision.object, x.decision.object);
      EXPECT_EQ(y.decision.declared, x.decision.declared);
      EXPECT_EQ(y.decision.rule, x.decision.rule);
      EXPECT_EQ(y.decision.reason, x.decision.reason);
      EXPECT_EQ(y.splitFrom, x.splitFrom);
      ASSERT_EQ(y.candidates.size(), x.candidates.size());
      for (std::size_t k = 0; k < x.candidates.size(); ++k) {
        const CandidateResult& p = x.candidates[k];
        const CandidateResult& q = y.candidates[k];
        EXPECT_EQ(q.objectId, p.objectId);
        EXPECT_EQ(q.ransac, p.ransac);
        EXPECT_EQ(q.siftAngle, p.siftAngle);
        EXPECT_EQ(q.verification, p.verification);
        EXPECT_TRUE(q.pose.isApprox(p.pose, 1e-12));
        EXPECT_EQ(q.metafeatures, p.metafeatures);
        ASSERT_EQ(q.inliers.size(), p.inliers.size());
        for (std::size_t i = 0; i < p.inliers.size(); ++i) {
          EXPECT_EQ(q.inliers[i].pixel, p.inliers[i].pixel);
          EXPECT_LT((q.inliers[i].model - p.inliers[i].model).norm(), 1e-4f);  // 0.1 mm
        }
      }
    }
  }
  // The CSV beside it holds the same declared hypotheses (what the detector reports).
  const HypothesisSet fromCsv = readBopResults(csv).hypotheses;
  const HypothesisSet all = run.hypotheses();
  std::size_t declared = 0;
  for (const auto& [key, hyps] : all.byView())
    declared += std::size_t(
        std::count_if(hyps.begin(), hyps.end(), [](const Hypothesis& h) { return h.declared; }));
  EXPECT_EQ(fromCsv.size(), declared);
}

TEST(DetectionRun, ABrokenBreakdownIsAnErrorNamingTheFile) {
  const auto dir = test::freshDir("breakdown_broken");
  const auto file = dir / "bad.json";
  for (const char* text :
       {"{", "[]", R"({"views": []})",
        R"({"format": "gtstudio-detections", "version": 2, "tolerances": {"sift": 1, "color": 1,
           "shape": 1}, "views": [{"scene_id": 1, "im_id": 0, "image_size": [4, 4],
           "plane": null, "dropped_clusters": 0, "seconds": {"segmentation": 0, "features": 0,
           "pose": 0, "verification": 0, "total": 0}, "clusters": [{"mask_runs": [10, 99]}]}]})"}) {
    std::ofstream(file) << text;
    try {
      readDetectionBreakdown(file);
      ADD_FAILURE() << "accepted " << text;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("bad.json"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace gts::detect
