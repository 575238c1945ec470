// The three methods evaluated again from a stored detection run: deciding a stored cluster again
// with the detector's own thresholds gives the detector's decision, and the evaluation of every
// method and label set adds up to what scoring those decisions directly gives.
#include <gtest/gtest.h>

#include <fstream>

#include <opencv2/imgcodecs.hpp>

#include "detect_data.h"
#include "gts/detect/detector.h"
#include "gts/detect/occlusions.h"
#include "gts/detect/params.h"
#include "gts/detect/run.h"
#include "gts/eval/failures.h"
#include "gts/eval/method_evaluation.h"
#include "gts/eval/method_report.h"
#include "gts/eval/pose_accuracy.h"

namespace gts {
namespace {

TEST(MethodEvaluation, StoredClustersDecidedAgainMatchTheDetectorAndAddUp) {
  const auto dataset = openDataset(test::smallDetectDataset());
  const detect::ModelSet& models = test::smallDetectModels();
  const detect::Detector detector(models);
  detect::DetectionRun run;
  NullProgress progress;
  std::vector<detect::ViewIndex> views;
  for (std::size_t v = 0; v < dataset->scenes()[0].views.size(); ++v)
    views.push_back({0, v});
  detect::detectViews(
      *dataset, detector, views, progress,
      [&](const detect::ViewIndex&, int s, int v, detect::ViewDetections&& d) {
        run.views[{s, v}] = std::make_shared<const detect::ViewDetections>(std::move(d));
      });
  ASSERT_EQ(run.views.size(), views.size());
  for (const auto& [key, d] : run.views)
    for (detect::ClusterResult r : d->clusters) {
      const detect::RuleDecision again = detect::decideCluster(r, detector.params().rules, nullptr);
      EXPECT_EQ(again.object, r.decision.object);
      EXPECT_EQ(again.declared, r.decision.declared);
      EXPECT_EQ(again.rule, r.decision.rule);
    }

  detect::OcclusionParams op;
  op.viewsPerObject = 2;
  op.occlusionsPerView = 2;
  const auto sim = detect::simulateOcclusions(*dataset, detector, op, progress);
  detect::BlenderSet blenders;
  blenders.modelsHash = models.inputHash;
  blenders.scores = detect::trainBlender(
      detect::BlendMethod::Scores, detect::blendExamples(detect::BlendMethod::Scores, sim.samples));
  blenders.scoresAndMetafeatures = detect::trainBlender(
      detect::BlendMethod::ScoresAndMetafeatures,
      detect::blendExamples(detect::BlendMethod::ScoresAndMetafeatures, sim.samples));

  MethodEvaluationOptions options;
  options.rules = detector.params().rules;
  options.colorRatios = {1.0};  // sorted after the learnt r_color, which comes first
  const InstancesOf instancesOf = [&](std::size_t s, std::size_t v) {
    return dataset->instances(s, v);
  };
  const auto results = evaluateMethods(*dataset, instancesOf, run, &blenders, options, progress);
  ASSERT_EQ(results.size(), 9u) << "3 methods x 3 label sets";
  EXPECT_EQ(results[0].method, detect::BlendMethod::None);
  EXPECT_EQ(results[0].labels, LabelSet::Original);
  EXPECT_EQ(results[8].method, detect::BlendMethod::ScoresAndMetafeatures);
  EXPECT_EQ(results[8].labels, LabelSet::Twenty);
  // One scene: no other scene to choose on, so it is scored with the first setting - for no
  // blending the detector's own r_color, i.e. exactly the run's decisions.
  for (std::size_t l = 0; l < 3; ++l) {
    const MethodLabelResult& r = results[l];
    ASSERT_EQ(r.scenes.size(), 1u);
    EXPECT_DOUBLE_EQ(r.scenes[0].setting.rColor, detector.params().rules.rColor);
    const Evaluation direct = evaluate(*dataset, run.hypotheses(), options.match, r.labels,
                                       progress, ViewScope::ViewsWithHypotheses);
    EXPECT_EQ(r.total, direct.total) << toString(r.labels);
  }
  // The curve: one point per threshold tried, lowest first, each a total over the scenes.
  for (const MethodLabelResult& r : results) {
    ASSERT_FALSE(r.curve.empty());
    for (std::size_t i = 1; i < r.curve.size(); ++i)
      EXPECT_LT(r.curve[i - 1].threshold, r.curve[i].threshold);
  }
  // Each result's hypotheses are the detections as it scored them.
  for (const MethodLabelResult& r : results)
    EXPECT_EQ(evaluate(*dataset, r.hypotheses, options.match, r.labels, progress,
                       ViewScope::ViewsWithHypotheses)
                  .total,
              r.total)
        << detect::toString(r.method) << " " << toString(r.labels);
  const std::string table = methodTableText(results);
  EXPECT_NE(table.find("Willow-Vis [blending+mf]"), std::string::npos) << table;
  const auto dir = test::freshDir("method_report");
  std::vector<std::vector<Failure>> failures;
  std::size_t failureRows = 0;
  for (const MethodLabelResult& r : results) {
    const Evaluation e = evaluate(*dataset, r.hypotheses, options.match, r.labels, progress,
                                  ViewScope::ViewsWithHypotheses);
    failures.push_back(listFailures(*dataset, instancesOf, r.hypotheses, e));
    EXPECT_EQ(failures.back().size(), std::size_t(r.total.falsePositives + r.total.falseNegatives));
    failureRows += failures.back().size();
  }
  ASSERT_GT(failureRows, 0u);
  writeMethodReport(dir / "report", results, {}, {}, failures, "test", false);
  {
    // One row per failure of every result, under a header; "missed, 45 % visible" quoted.
    std::ifstream in(dir / "report" / "failures.csv");
    std::string line;
    std::getline(in, line);
    EXPECT_EQ(line.rfind("label_set,method,verification,thresholds,kind,", 0), 0u) << line;
    std::size_t rows = 0;
    bool quoted = false;
    while (std::getline(in, line)) {
      ++rows;
      quoted = quoted || line.find(",\"missed, ") != std::string::npos;
    }
    EXPECT_EQ(rows, failureRows);
    EXPECT_TRUE(quoted || failureRows == 0);
  }
  for (const char* f : {"report.md", "methods.csv", "scenes.csv", "poses.csv", "report.json",
                        "per_scene_f_vis.png", "precision_recall_twenty.png"}) {
    EXPECT_TRUE(std::filesystem::exists(dir / "report" / f)) << f;
  }
  // The plots are real PNG images of the size drawn.
  const cv::Mat plot = cv::imread((dir / "report" / "per_scene_f_vis.png").string());
  EXPECT_EQ(plot.cols, 960);
  EXPECT_EQ(plot.rows, 480);
  EXPECT_THROW(writeMethodReport(dir / "report", results, {}, {}, {}, "test", false), Error);

  // A run evaluated as detected: its own decisions, named by its verification.
  detect::DetectorParams verified = detector.params();
  verified.verify.method = detect::VerifyMethod::Mcts;
  verified.verify.physics = true;
  run.paramsJson = detect::detectorParamsJson(verified);
  const auto asDetected = evaluateAsDetected(*dataset, instancesOf, run, options, progress);
  ASSERT_EQ(asDetected.size(), 3u);
  for (const MethodLabelResult& r : asDetected) {
    EXPECT_TRUE(r.variant.asDetected);
    EXPECT_EQ(r.variant.verify, detect::VerifyMethod::Mcts);
    EXPECT_TRUE(r.variant.physics);
    EXPECT_FALSE(r.variant.declaredOnly);
    EXPECT_EQ(r.total, evaluate(*dataset, run.hypotheses(), options.match, r.labels, progress,
                                ViewScope::ViewsWithHypotheses)
                           .total);
    ASSERT_EQ(r.scenes.size(), 1u);
    EXPECT_EQ(r.scenes[0].counts, r.total);
    EXPECT_DOUBLE_EQ(r.scenes[0].setting.rColor, detector.params().rules.rColor);
  }
  EXPECT_NE(methodTableText(asDetected).find("Willow-Vis [no blending + MCTS + physics]"),
            std::string::npos);
  std::vector<MethodLabelResult> both = results;
  both.insert(both.end(), asDetected.begin(), asDetected.end());
  writeMethodReport(dir / "both", both, {}, {}, {}, "test", false);
  std::ifstream methodsCsv(dir / "both" / "methods.csv");
  const std::string csv((std::istreambuf_iterator<char>(methodsCsv)), {});
  EXPECT_NE(csv.find("Willow-Vis,none,mcts+physics,as-detected,"), std::string::npos) << csv;
  EXPECT_NE(csv.find("Willow-Vis,blending+mf,none,leave-one-out,"), std::string::npos) << csv;
  // A run as detected without verification, and one deciding only the declared clusters, have
  // names of their own.
  RunVariant plain{true, detect::VerifyMethod::None, false, false};
  EXPECT_EQ(methodName(detect::BlendMethod::Scores, plain), "blending, as detected");
  EXPECT_EQ(methodName(detect::BlendMethod::Scores, RunVariant{}), "blending");
  RunVariant declared{true, detect::VerifyMethod::Mcts, true, true};
  EXPECT_EQ(methodName(detect::BlendMethod::None, declared),
            "no blending + MCTS on the declared + physics");
  EXPECT_EQ(verificationKey(declared), "mcts-declared+physics");
}

}  // namespace
}  // namespace gts

namespace gts {
namespace {

// The true poses as results: every error is (nearly) zero and every counted instance is
// recalled at every threshold; poses moved by 1 cm show 10 mm of translation error.
TEST(PoseAccuracy, TruePosesAreRecalledAndAShiftIsMeasured) {
  const auto dataset = openDataset(test::smallDetectDataset());
  const InstancesOf instancesOf = [&](std::size_t s, std::size_t v) {
    return dataset->instances(s, v);
  };
  auto resultsMovedBy = [&](const Eigen::Vector3d& shift) {
    HypothesisSet set;
    for (std::size_t v = 0; v < dataset->scenes()[0].views.size(); ++v) {
      const SceneInfo& scene = dataset->scenes()[0];
      std::vector<Hypothesis> hyps;
      for (const GtInstance& g : dataset->instances(0, v)) {
        Hypothesis h;
        h.sceneId = scene.id;
        h.viewId = scene.views[v].id;
        h.objectId = g.objectId;
        h.pose = Eigen::Translation3d(shift) * g.pose;
        h.score = 1;
        hyps.push_back(h);
      }
      set.setView(scene.id, scene.views[v].id, std::move(hyps));
    }
    return set;
  };
  NullProgress progress;
  const HypothesisSet exact = resultsMovedBy(Eigen::Vector3d::Zero());
  const Evaluation e = evaluate(*dataset, instancesOf, exact, {}, LabelSet::Original, progress);
  ASSERT_GT(e.total.truePositives, 0);
  const PoseAccuracy a = poseAccuracy(*dataset, instancesOf, exact, e, progress);
  ASSERT_EQ(int(a.truePositives.size()), e.total.truePositives);
  for (const TruePositivePose& p : a.truePositives) {
    EXPECT_LT(p.errors.translation, 1e-9);
    EXPECT_LT(p.errors.add, 1e-6);
    EXPECT_LT(p.errors.mssd, 1e-6);
    EXPECT_LT(p.errors.mspd, 1e-3);
    EXPECT_LT(p.errors.vsd20, 1e-9);
    EXPECT_GT(p.errors.diameter, 0.02);
  }
  const double recall = double(e.total.truePositives) / a.targets;
  EXPECT_NEAR(a.ar, recall, 1e-12);
  EXPECT_NEAR(a.arVsd, recall, 1e-12);
  EXPECT_NEAR(a.addRecall, recall, 1e-12);
  EXPECT_NEAR(a.addsRecall, recall, 1e-12);

  const HypothesisSet moved = resultsMovedBy(Eigen::Vector3d(0.01, 0, 0));
  const Evaluation m = evaluate(*dataset, instancesOf, moved, {}, LabelSet::Original, progress);
  const PoseAccuracy b = poseAccuracy(*dataset, instancesOf, moved, m, progress);
  ASSERT_FALSE(b.truePositives.empty());
  for (const TruePositivePose& p : b.truePositives) {
    EXPECT_NEAR(p.errors.translation, 0.01, 1e-9);
    EXPECT_NEAR(p.errors.add, 0.01, 1e-9);
    EXPECT_LE(p.errors.adds, 0.01 + 1e-9);
  }
  EXPECT_LT(b.ar, a.ar) << "a 1 cm error fails the tightest thresholds";
  // ADD is 1 cm for every one: recalled at 0.1 d only for objects wider than 10 cm.
  int wide = 0;
  for (const TruePositivePose& p : b.truePositives)
    wide += p.errors.diameter > 0.1;
  EXPECT_NEAR(b.addRecall, double(wide) / b.targets, 1e-12);
  EXPECT_GE(b.addsRecall, b.addRecall);
  EXPECT_NE(poseAccuracyText(b).find("translation 10.0 mm"), std::string::npos)
      << poseAccuracyText(b);
}

}  // namespace
}  // namespace gts

namespace gts {
namespace {

// The failure list, the confusion matrix and the visibility histogram of a set with one
// instance left out and one declared as the wrong object.
TEST(Failures, ListedCountedAndConfused) {
  const auto dataset = openDataset(test::smallDetectDataset());
  const InstancesOf instancesOf = [&](std::size_t s, std::size_t v) {
    return dataset->instances(s, v);
  };
  const SceneInfo& scene = dataset->scenes()[0];
  HypothesisSet set;
  int wrongAs = 0, wrongTrue = 0, droppedObject = 0;
  for (std::size_t v = 0; v < scene.views.size(); ++v) {
    std::vector<Hypothesis> hyps;
    const auto instances = dataset->instances(0, v);
    for (std::size_t i = 0; i < instances.size(); ++i) {
      Hypothesis h;
      h.sceneId = scene.id;
      h.viewId = scene.views[v].id;
      h.objectId = instances[i].objectId;
      h.pose = instances[i].pose;
      h.score = 1;
      if (v == 0 && i == 0) {
        droppedObject = h.objectId;
        continue;
      }
      if (v == 0 && i == 1) {
        wrongTrue = h.objectId;
        h.objectId = wrongAs = h.objectId == 1 ? 2 : 1;
      }
      hyps.push_back(h);
    }
    set.setView(scene.id, scene.views[v].id, std::move(hyps));
  }
  ASSERT_NE(droppedObject, 0);
  ASSERT_NE(wrongTrue, 0);
  NullProgress progress;
  const Evaluation e = evaluate(*dataset, instancesOf, set, {}, LabelSet::Original, progress);
  const auto failures = listFailures(*dataset, instancesOf, set, e);
  int fp = 0, fn = 0;
  for (const Failure& f : failures) {
    if (f.kind == Failure::Kind::FalsePositive) {
      ++fp;
      EXPECT_EQ(f.objectId, wrongAs);
      EXPECT_EQ(f.trueObjectId, wrongTrue);
      EXPECT_NE(f.why.find("object " + std::to_string(wrongTrue) + " is there"), std::string::npos)
          << f.why;
    } else {
      ++fn;
    }
  }
  EXPECT_EQ(fp, e.total.falsePositives);
  EXPECT_EQ(fn, e.total.falseNegatives);
  EXPECT_EQ(fp, 1);
  EXPECT_EQ(fn, 2) << "the instance left out and the one declared as another object";

  const ConfusionMatrix c = confusionMatrix(*dataset, instancesOf, set, e);
  const std::size_t n = c.objects.size();
  int diagonal = 0, missed = 0;
  for (std::size_t i = 0; i < n; ++i) {
    diagonal += c.counts[i][i];
    missed += c.counts[n][i];
  }
  EXPECT_EQ(diagonal, e.total.truePositives);
  EXPECT_EQ(missed, e.total.falseNegatives);
  const auto at = [&](int id) {
    return std::size_t(std::find(c.objects.begin(), c.objects.end(), id) - c.objects.begin());
  };
  EXPECT_EQ(c.counts[at(wrongAs)][at(wrongTrue)], 1);

  const VisibilityHistogram hist = visibilityHistogram(instancesOf, e);
  int detected = 0, lost = 0;
  for (std::size_t b = 0; b < hist.detected.size(); ++b) {
    detected += hist.detected[b];
    lost += hist.missed[b];
  }
  EXPECT_EQ(detected, e.total.truePositives) << "the generator knows every fraction";
  EXPECT_EQ(lost, e.total.falseNegatives);
}

}  // namespace
}  // namespace gts
