// The three methods evaluated again from a stored detection run: deciding a stored cluster again
// with the detector's own thresholds gives the detector's decision, and the evaluation of every
// method and label set adds up to what scoring those decisions directly gives.
#include <gtest/gtest.h>

#include "detect_data.h"
#include "gts/detect/detector.h"
#include "gts/detect/occlusions.h"
#include "gts/detect/run.h"
#include "gts/eval/method_evaluation.h"
#include "gts/eval/method_report.h"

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
  const std::string table = methodTableText(results);
  EXPECT_NE(table.find("Willow-Vis [blending+mf]"), std::string::npos) << table;
  const auto dir = test::freshDir("method_report");
  writeMethodReport(dir / "report", results, "test", false);
  for (const char* f : {"report.md", "methods.csv", "scenes.csv", "report.json"})
    EXPECT_TRUE(std::filesystem::exists(dir / "report" / f)) << f;
  EXPECT_THROW(writeMethodReport(dir / "report", results, "test", false), Error);
}

}  // namespace
}  // namespace gts
