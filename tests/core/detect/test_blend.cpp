// Multimodal blending: the feature vectors of Fig. 4, the ranking SVM on toy sets whose answer
// is known, the blended rules, the blender file, and simulated occlusions on a generated dataset.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "detect_data.h"
#include "gts/common/error.h"
#include "gts/detect/blend.h"
#include "gts/detect/detector.h"
#include "gts/detect/occlusions.h"
#include "gts/detect/run.h"
#include "gts/synth/rng.h"

namespace gts::detect {
namespace {

CandidateResult candidate(int ransac, int sift, int color, int shape) {
  CandidateResult c;
  c.ransac = ransac;
  c.verification = {sift, color, shape};
  c.metafeatures = {0.5, 0.25, 2.0, 1, 0, 1, 0};
  return c;
}

TEST(Blend, FeaturesArePairwiseProductsOfMetafeaturesAndScores) {
  const CandidateResult c = candidate(20, 50, 30, 10);
  const std::array<int, kModalities> features{100, 60, 40};  // sift, color, shape
  // Scores as shares of the cluster's features of their modality (RANSAC of SIFT's).
  const auto s = blendScores(c, features);
  EXPECT_DOUBLE_EQ(s[0], 0.2);
  EXPECT_DOUBLE_EQ(s[1], 0.5);
  EXPECT_DOUBLE_EQ(s[2], 0.5);
  EXPECT_DOUBLE_EQ(s[3], 0.25);

  EXPECT_TRUE(blendFeatures(BlendMethod::None, c, features).empty());
  const auto plain = blendFeatures(BlendMethod::Scores, c, features);
  ASSERT_EQ(int(plain.size()), blendFeatureCount(BlendMethod::Scores));
  EXPECT_EQ(plain, std::vector<double>(s.begin(), s.end()));

  const auto mf = blendFeatures(BlendMethod::ScoresAndMetafeatures, c, features);
  ASSERT_EQ(int(mf.size()), 32);
  ASSERT_EQ(int(mf.size()), blendFeatureCount(BlendMethod::ScoresAndMetafeatures));
  for (int i = 0; i < 8; ++i)
    for (int k = 0; k < 4; ++k) {
      const double m = i == 0 ? 1.0 : c.metafeatures[std::size_t(i - 1)];
      EXPECT_DOUBLE_EQ(mf[std::size_t(i * 4 + k)], m * s[std::size_t(k)]) << i << " " << k;
    }
  EXPECT_EQ(blendFeatureName(BlendMethod::ScoresAndMetafeatures, 0), "ransac");
  EXPECT_EQ(blendFeatureName(BlendMethod::ScoresAndMetafeatures, 4 + 2), "median_saturation*color");
  EXPECT_EQ(blendFeatureName(BlendMethod::ScoresAndMetafeatures, 31), "first_sift*shape");
  // No features of a modality: that score is 0, not a division by zero.
  const auto none = blendScores(c, {0, 0, 0});
  for (double v : none)
    EXPECT_EQ(v, 0.0);
}

TEST(Blend, MethodNamesRoundTripAndUnknownOnesAreRefused) {
  for (BlendMethod m : {BlendMethod::None, BlendMethod::Scores, BlendMethod::ScoresAndMetafeatures})
    EXPECT_EQ(blendMethodFromString(toString(m)), m);
  EXPECT_THROW(blendMethodFromString("blend"), Error);
}

// Clusters where only the second score (think colour) tells the true object from the others;
// the first is noise. A ranking SVM must weigh the second and rank the truth first everywhere.
std::vector<BlendExample> separableSet(int n, std::uint64_t seed) {
  synth::Rng rng(seed);
  std::vector<BlendExample> set;
  for (int i = 0; i < n; ++i) {
    BlendExample e;
    const int candidates = rng.uniformInt(2, 5);
    e.truth = rng.uniformInt(0, candidates - 1);
    for (int j = 0; j < candidates; ++j) {
      const double informative = j == e.truth ? rng.uniform(0.6, 1.0) : rng.uniform(0.0, 0.4);
      e.candidates.push_back({rng.uniform(0.0, 1.0), informative, 0.0, 0.0});
    }
    set.push_back(std::move(e));
  }
  return set;
}

TEST(Blend, TheRankingSvmSolvesASeparableSet) {
  const auto train = separableSet(300, 1);
  const Blender b = trainBlender(BlendMethod::Scores, train);
  ASSERT_EQ(b.weights.size(), 4u);
  EXPECT_EQ(b.examples, 300);
  EXPECT_DOUBLE_EQ(b.trainingAccuracy, 1.0);
  EXPECT_GT(b.weights[1], 0.0);
  EXPECT_GT(b.weights[1], 4 * std::abs(b.weights[0])) << "the noise score should weigh little";
  // And it generalises: unseen clusters of the same kind are ranked right.
  int right = 0;
  const auto test = separableSet(200, 2);
  for (const BlendExample& e : test) {
    int best = 0;
    for (std::size_t j = 1; j < e.candidates.size(); ++j)
      if (b.score(e.candidates[j]) > b.score(e.candidates[std::size_t(best)])) best = int(j);
    right += best == e.truth;
  }
  EXPECT_EQ(right, 200);
}

TEST(Blend, AWrongSignWouldLoseEveryExample) {
  // The truth has the smaller first score everywhere: the learnt weight must be negative (a
  // solver whose sign were read the wrong way round would rank everything backwards).
  std::vector<BlendExample> set;
  for (int i = 0; i < 50; ++i)
    set.push_back({{{0.1 + 0.001 * i, 0, 0, 0}, {0.9, 0, 0, 0}}, 0});
  const Blender b = trainBlender(BlendMethod::Scores, set);
  EXPECT_LT(b.weights[0], 0.0);
  EXPECT_DOUBLE_EQ(b.trainingAccuracy, 0.0) << "the truth scores below 0, under the zero vector";
}

TEST(Blend, ExamplesWithoutTheirTrueObjectTeachNothing) {
  std::vector<BlendExample> set = {{{{0.5, 0.5, 0, 0}}, -1}};
  EXPECT_THROW(trainBlender(BlendMethod::Scores, set), Error);
  set.push_back({{{0.5, 0.5, 0, 0}}, 0});
  EXPECT_EQ(trainBlender(BlendMethod::Scores, set).examples, 1);
  // Vectors of the wrong length are an error, not a silent truncation.
  set.push_back({{{0.5, 0.5}}, 0});
  EXPECT_THROW(trainBlender(BlendMethod::Scores, set), Error);
  EXPECT_THROW(trainBlender(BlendMethod::None, separableSet(5, 3)), Error);
}

TEST(Blend, TheBlendedRulesDeclareTheBestPlausibleAboveTheThreshold) {
  RuleParams p;
  p.rColor = 0.3;
  p.blendThreshold = 0.5;
  auto cand = [](int object, int ransac, int color, double blended) {
    CandidateScores c{object, ransac, {10, color, 10}, -1, blended};
    return c;
  };
  // The highest blended score wins even with the lower RANSAC score.
  RuleDecision d = applyBlendedRules({cand(0, 50, 60, 0.7), cand(1, 20, 60, 0.9)}, 100, p);
  EXPECT_TRUE(d.declared);
  EXPECT_EQ(d.object, 1);
  EXPECT_DOUBLE_EQ(d.blended, 0.9);
  // Below the threshold: rejected, by that rule.
  d = applyBlendedRules({cand(0, 50, 60, 0.4)}, 100, p);
  EXPECT_FALSE(d.declared);
  EXPECT_EQ(d.rule, Rule::BlendThreshold);
  // The colour check still rules out a candidate: the plausible one is preferred, and with none
  // plausible the best is rejected by colour.
  d = applyBlendedRules({cand(0, 50, 10, 2.0), cand(1, 20, 60, 0.6)}, 100, p);
  EXPECT_EQ(d.object, 1);
  EXPECT_TRUE(d.declared);
  d = applyBlendedRules({cand(0, 50, 10, 2.0)}, 100, p);
  EXPECT_FALSE(d.declared);
  EXPECT_EQ(d.rule, Rule::ColorCheck);
  EXPECT_FALSE(applyBlendedRules({}, 100, p).declared);
}

TEST(Blend, TheBlenderFileRoundTripsAndBadOnesAreNamed) {
  const auto dir = test::freshDir("blend_file");
  BlenderSet set;
  set.modelsHash = "abc";
  set.occlusions = 7;
  set.scores = trainBlender(BlendMethod::Scores, separableSet(20, 4));
  std::vector<BlendExample> mf;
  for (const BlendExample& e : separableSet(20, 5)) {
    BlendExample x{{}, e.truth};
    for (const auto& phi : e.candidates) {
      std::vector<double> v(32, 0.0);
      std::copy(phi.begin(), phi.end(), v.begin());
      x.candidates.push_back(v);
    }
    mf.push_back(x);
  }
  set.scoresAndMetafeatures = trainBlender(BlendMethod::ScoresAndMetafeatures, mf);
  const auto file = blenderFileOf(dir);
  writeBlenderSet(set, file);
  const BlenderSet back = readBlenderSet(file);
  EXPECT_EQ(back.modelsHash, "abc");
  EXPECT_EQ(back.occlusions, 7);
  EXPECT_EQ(back.scores.weights, set.scores.weights);
  EXPECT_EQ(back.scoresAndMetafeatures.weights, set.scoresAndMetafeatures.weights);
  EXPECT_EQ(back.of(BlendMethod::Scores)->method, BlendMethod::Scores);

  auto expectNamed = [&](const std::string& text) {
    const auto bad = dir / "bad.json";
    std::ofstream(bad) << text;
    try {
      readBlenderSet(bad);
      ADD_FAILURE() << "accepted " << text;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("bad.json"), std::string::npos) << e.what();
    }
  };
  expectNamed("{");
  expectNamed("[]");
  expectNamed(R"({"format": "gtstudio-blender", "version": 1})");
  expectNamed(R"({"format": "gtstudio-blender", "version": 1, "models_hash": "x",
                  "blending": {"method": "blending", "weights": [1, 2]},
                  "blending+mf": {"method": "blending+mf", "weights": []}})");
  expectNamed(R"({"format": "gtstudio-blender", "version": 1, "models_hash": "x",
                  "blending": {"method": "blending+mf", "weights": [1, 2, 3, 4]},
                  "blending+mf": {"method": "blending+mf", "weights": []}})");
  EXPECT_THROW(readBlenderSet(dir / "absent.json"), Error);
}

TEST(Blend, ADetectorRefusesBlendingWithoutItsBlender) {
  const ModelSet& models = test::smallDetectModels();
  DetectorParams p;
  p.blending = BlendMethod::Scores;
  EXPECT_THROW(Detector(models, p), Error);
  BlenderSet other;
  other.modelsHash = "not these models";
  other.scores.method = BlendMethod::Scores;
  other.scores.weights = {1, 0, 0, 0};
  EXPECT_THROW(Detector(models, p, &other), Error);
}

TEST(Blend, SimulatedOcclusionsTrainABlenderThatTheDetectorUses) {
  const auto dataset = openDataset(test::smallDetectDataset());
  const ModelSet& models = test::smallDetectModels();
  const Detector plain(models);
  OcclusionParams op;
  op.viewsPerObject = 3;
  op.occlusionsPerView = 2;
  NullProgress progress;
  const OcclusionRun run = simulateOcclusions(*dataset, plain, op, progress);
  ASSERT_GE(run.samples.size(), 20u) << "4 objects x 3 views x 2 occlusions, few redrawn";
  int withTruth = 0, fitted = 0;
  for (const OcclusionSample& s : run.samples) {
    EXPECT_GE(s.visibleFraction, op.minVisible);
    EXPECT_LE(s.visibleFraction, 1.0);
    EXPECT_GT(s.cluster.features[0], 0);
    withTruth += s.truth() >= 0;
    fitted += std::any_of(s.cluster.candidates.begin(), s.cluster.candidates.end(),
                          [](const CandidateResult& c) { return std::isfinite(c.fitExplained); });
  }
  // The blender learns from the detector as it runs on test views, resting fits included (a
  // simulated cluster without its height above the table had none).
  EXPECT_GT(fitted, 0);
  EXPECT_GE(withTruth, int(run.samples.size()) * 3 / 4)
      << "the true object should be among the candidates of most occluded views";
  // Deterministic: the same seed gives the same samples.
  const OcclusionRun again = simulateOcclusions(*dataset, plain, op, progress);
  ASSERT_EQ(again.samples.size(), run.samples.size());
  for (std::size_t i = 0; i < run.samples.size(); ++i)
    EXPECT_EQ(again.samples[i].cluster.features, run.samples[i].cluster.features);

  BlenderSet set;
  set.modelsHash = models.inputHash;
  set.scores = trainBlender(BlendMethod::Scores, blendExamples(BlendMethod::Scores, run.samples));
  set.scoresAndMetafeatures =
      trainBlender(BlendMethod::ScoresAndMetafeatures,
                   blendExamples(BlendMethod::ScoresAndMetafeatures, run.samples));
  EXPECT_GE(set.scores.trainingAccuracy, 0.7);

  DetectorParams p;
  p.blending = BlendMethod::ScoresAndMetafeatures;
  p.rules.blendThreshold = -1e9;  // declare every cluster's best
  const Detector blending(models, p, &set);
  const auto view = dataset->view(0, 0);
  const ViewDetections d = blending.detect(detectionInput(*dataset, *view));
  ASSERT_FALSE(d.clusters.empty());
  for (const ClusterResult& r : d.clusters) {
    for (const CandidateResult& c : r.candidates) {
      EXPECT_TRUE(std::isfinite(c.blended));
      EXPECT_NEAR(c.blended,
                  set.scoresAndMetafeatures.score(
                      blendFeatures(BlendMethod::ScoresAndMetafeatures, c, r.features)),
                  1e-12);
    }
    if (r.decision.object >= 0) {
      EXPECT_NE(r.decision.rule, Rule::RatioTest);
    }
  }
  // The hypotheses carry the blended score as their score.
  for (const Hypothesis& h : toHypotheses(d, 1, 1)) {
    ASSERT_TRUE(h.modalityScores.count("blended"));
    EXPECT_DOUBLE_EQ(h.score, h.modalityScores.at("blended"));
  }
}

}  // namespace
}  // namespace gts::detect
