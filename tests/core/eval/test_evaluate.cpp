// Evaluating a hypothesis set over a whole dataset: per-view, per-scene and total counts, the
// view scope, results for views the dataset lacks, progress and cancel.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <ostream>

#include "gts/eval/evaluate.h"
#include "gts/eval/imposters.h"

namespace gts {

// Readable failure messages for Counts comparisons.
inline void PrintTo(const Counts& c, std::ostream* os) {
  *os << "{TP " << c.truePositives << ", FP " << c.falsePositives << ", FN " << c.falseNegatives
      << ", ignored " << c.ignored << ", not declared " << c.notDeclared << ", on imposters "
      << c.onImposters << "}";
}

namespace {

// Ground truth in memory: view v of every scene holds objects 1..v+1 at x = 0.2 * object; object
// 1 is labelled fully occluded in view 2.
class MemoryBackend : public DatasetBackend {
 public:
  std::string formatName() const override { return "memory"; }
  View loadView(const SceneInfo& scene, const ViewInfo& info) const override {
    View v;
    v.sceneId = scene.id;
    v.viewId = info.id;
    v.instances = loadInstances(scene, info);
    return v;
  }
  std::vector<GtInstance> loadInstances(const SceneInfo&, const ViewInfo& info) const override {
    std::vector<GtInstance> out;
    for (int o = 1; o <= info.id + 1; ++o) {
      GtInstance g;
      g.objectId = o;
      g.pose.translation() = Eigen::Vector3d(0.2 * o, 0, 1);
      g.label = info.id == 2 && o == 1 ? VisibilityLabel::FullyOccluded : VisibilityLabel::Visible;
      out.push_back(g);
    }
    return out;
  }
  // A 10 x 10 x 30 cm box with its origin at a corner of its base, as many meshes have it.
  Mesh loadMesh(const ObjectModel&) const override {
    Mesh m;
    for (int i = 0; i < 8; ++i)
      m.vertices.emplace_back(i & 1 ? 0.1f : 0.f, i & 2 ? 0.1f : 0.f, i & 4 ? 0.3f : 0.f);
    m.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                   {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
    return m;
  }
};

Dataset makeDataset(std::vector<ObjectModel> models = {}) {
  std::vector<SceneInfo> scenes(2);
  for (int s = 0; s < 2; ++s) {
    scenes[s].id = 10 + s;
    scenes[s].name = "T_" + std::to_string(10 + s);
    for (int v = 0; v < 3; ++v) {
      ViewInfo vi;
      vi.id = v;
      scenes[s].views.push_back(vi);
    }
  }
  return Dataset("/mem", std::make_unique<MemoryBackend>(), std::move(models), scenes);
}

Hypothesis hyp(int scene, int view, int object, double score, double xOffset = 0.0) {
  Hypothesis h;
  h.sceneId = scene;
  h.viewId = view;
  h.objectId = object;
  h.score = score;
  h.pose.translation() = Eigen::Vector3d(0.2 * object + xOffset, 0, 1);
  return h;
}

class RecordingProgress : public ProgressSink {
 public:
  void report(double f, const std::string&) override {
    fractions.push_back(f);
    if (cancelAfter >= 0 && static_cast<int>(fractions.size()) > cancelAfter) stop = true;
  }
  bool cancelled() const override { return stop; }
  std::vector<double> fractions;
  int cancelAfter = -1;
  bool stop = false;
};

// Scene 10: view 0 found (1 TP), view 1 one found and one 10 cm off (1 TP, 1 FP, 1 FN), view 2
// the fully occluded object 1 "found" and object 3 (1 TP + 1 TP/FP by label set, 1 FN).
// Scene 11: no hypotheses at all (1 + 2 + 3 objects missed), plus a results line for a view
// scene 11 does not have.
HypothesisSet makeHypotheses() {
  HypothesisSet set;
  set.add(hyp(10, 0, 1, 0.9));
  set.add(hyp(10, 1, 1, 0.8));
  set.add(hyp(10, 1, 2, 0.7, 0.1));
  set.add(hyp(10, 2, 1, 0.6));
  set.add(hyp(10, 2, 3, 0.5));
  set.add(hyp(11, 7, 1, 0.5));
  return set;
}

TEST(Evaluate, CountsPerViewPerSceneAndInTotal) {
  const Dataset d = makeDataset();
  RecordingProgress progress;
  const Evaluation e = evaluate(d, makeHypotheses(), MatchOptions{}, LabelSet::Original, progress);

  ASSERT_EQ(e.views.size(), 6u);
  EXPECT_EQ(e.views[1].sceneId, 10);
  EXPECT_EQ(e.views[1].viewId, 1);
  EXPECT_EQ(e.views[1].match.counts, (Counts{1, 1, 1, 0, 0}));
  EXPECT_EQ(e.views[2].match.counts, (Counts{2, 0, 1, 0, 0}));
  EXPECT_EQ(e.views[4].sceneIndex, 1u);
  EXPECT_EQ(e.views[4].viewIndex, 1u);
  EXPECT_EQ(e.views[4].match.instances.size(), 2u);

  ASSERT_EQ(e.scenes.size(), 2u);
  EXPECT_EQ(e.scenes[0].name, "T_10");
  EXPECT_EQ(e.scenes[0].counts, (Counts{4, 1, 2, 0, 0}));
  EXPECT_EQ(e.scenes[1].counts, (Counts{0, 0, 6, 0, 0}));
  EXPECT_EQ(e.total, (Counts{4, 1, 8, 0, 0}));
  EXPECT_DOUBLE_EQ(e.total.precision(), 0.8);
  EXPECT_DOUBLE_EQ(e.total.recall(), 1.0 / 3.0);
  EXPECT_DOUBLE_EQ(e.total.f1(), 8.0 / 17.0);

  ASSERT_EQ(e.unknownViews.size(), 1u);
  EXPECT_EQ(e.unknownViews[0], (HypothesisSet::ViewKey{11, 7}));

  ASSERT_FALSE(progress.fractions.empty());
  EXPECT_DOUBLE_EQ(progress.fractions.back(), 1.0);
  for (std::size_t i = 1; i < progress.fractions.size(); ++i)
    EXPECT_GE(progress.fractions[i], progress.fractions[i - 1]);
}

TEST(Evaluate, VisTurnsTheFullyOccludedDetectionIntoAFalsePositive) {
  const Dataset d = makeDataset();
  NullProgress progress;
  const Evaluation e = evaluate(d, makeHypotheses(), MatchOptions{}, LabelSet::Vis, progress);
  EXPECT_EQ(e.labels, LabelSet::Vis);
  EXPECT_EQ(e.views[2].match.counts, (Counts{1, 1, 1, 0, 0}));
  EXPECT_EQ(e.views[2].match.instances[0].role, GtRole::Absent);
  EXPECT_EQ(e.scenes[1].counts, (Counts{0, 0, 5, 0, 0})) << "scene 11's view 2 too";
  EXPECT_EQ(e.total, (Counts{3, 2, 7, 0, 0}));
}

TEST(Evaluate, ScoresCorrectedGroundTruthFromAProvider) {
  // A project's corrections: object 2 of scene 10's view 1 is moved to where the hypothesis 10 cm
  // off put it, and object 1 of view 2 is relabelled visible. The provider's labels are scored,
  // not the dataset's.
  const Dataset d = makeDataset();
  const auto corrected = [&d](std::size_t s, std::size_t v) {
    auto instances = d.instances(s, v);
    if (s == 0 && v == 1) instances[1].pose.translation().x() += 0.1;
    if (s == 0 && v == 2) instances[0].label = VisibilityLabel::Visible;
    return instances;
  };
  NullProgress progress;
  const Evaluation e =
      evaluate(d, corrected, makeHypotheses(), MatchOptions{}, LabelSet::Vis, progress);
  EXPECT_EQ(e.views[1].match.counts, (Counts{2, 0, 0, 0, 0}));
  EXPECT_EQ(e.views[2].match.counts, (Counts{2, 0, 1, 0, 0}));
  const Evaluation plain = evaluate(d, makeHypotheses(), MatchOptions{}, LabelSet::Vis, progress);
  EXPECT_EQ(plain.views[1].match.counts, (Counts{1, 1, 1, 0, 0}));
}

TEST(Evaluate, ViewsWithHypothesesScopeSkipsViewsNeverRun) {
  const Dataset d = makeDataset();
  HypothesisSet set = makeHypotheses();
  set.setView(11, 0, {});  // the detector ran on view 0 of scene 11 and found nothing
  NullProgress progress;
  const Evaluation e = evaluate(d, set, MatchOptions{}, LabelSet::Original, progress,
                                ViewScope::ViewsWithHypotheses);
  ASSERT_EQ(e.views.size(), 4u);
  EXPECT_EQ(e.views[3].sceneId, 11);
  EXPECT_EQ(e.views[3].viewId, 0);
  ASSERT_EQ(e.scenes.size(), 2u);
  EXPECT_EQ(e.scenes[1].counts, (Counts{0, 0, 1, 0, 0}));
  EXPECT_EQ(e.total, (Counts{4, 1, 3, 0, 0}));
}

// A detection of a symmetric box turned half a turn about its vertical axis is right: poses are
// compared at the model's centre, not at its origin (at a corner of the base, 14 cm from where
// the flipped pose puts it). The CLI and the GUI's score panel compared origins and counted it
// a false positive while the per-view overlay, which used centres, showed it true.
TEST(Evaluate, PosesAreComparedAtTheModelCentre) {
  std::vector<ObjectModel> models(3);
  for (int o = 0; o < 3; ++o)
    models[std::size_t(o)].id = o + 1;
  const Dataset d = makeDataset(models);
  const std::map<int, Eigen::Vector3d> centres = modelCentresOf(d);
  ASSERT_EQ(centres.size(), 3u);
  EXPECT_TRUE(centres.at(2).isApprox(Eigen::Vector3d(0.05, 0.05, 0.15), 1e-6));

  Hypothesis flipped = hyp(10, 0, 1, 0.9);
  const Eigen::Vector3d c(0.05, 0.05, 0.15);
  const Eigen::Isometry3d gt = Eigen::Translation3d(0.2, 0, 1) * Eigen::Isometry3d::Identity();
  flipped.pose = gt * Eigen::Translation3d(c) * Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()) *
                 Eigen::Translation3d(-c);
  ASSERT_GT((flipped.pose.translation() - gt.translation()).norm(), 0.1);
  HypothesisSet set;
  set.add(flipped);
  NullProgress progress;
  const Evaluation e = evaluate(d, set, MatchOptions{}, LabelSet::Original, progress);
  EXPECT_EQ(e.views[0].match.counts, (Counts{1, 0, 0, 0, 0}));
  EXPECT_EQ(e.options.modelCentres.size(), 3u);
  // Without meshes the origins are all there is.
  const Evaluation bare =
      evaluate(makeDataset(), set, MatchOptions{}, LabelSet::Original, progress);
  EXPECT_EQ(bare.views[0].match.counts, (Counts{0, 1, 1, 0, 0}));
}

// A false positive whose model centre stands on a recorded imposter is counted as such; one
// elsewhere is not, and neither is a view without a camera pose (nowhere to place it).
TEST(Evaluate, CountsTheFalsePositivesThatStandOnAnImposter) {
  Dataset d = makeDataset();
  ImposterPlacement imposter;
  imposter.sceneId = 10;
  imposter.name = "imposter_1";
  // Camera 1 m above the scene origin: the camera point (0.6, 0, 1) is the scene's (0.6, 0, 0).
  imposter.modelToScene.translation() = Eigen::Vector3d(0.6, 0, 0);
  imposter.bounds =
      Eigen::AlignedBox3d(Eigen::Vector3d(-0.05, -0.05, -0.1), Eigen::Vector3d(0.05, 0.05, 0.1));
  d.imposters.push_back(imposter);
  std::vector<SceneInfo> scenes = d.scenes();
  Eigen::Isometry3d cameraToScene = Eigen::Isometry3d::Identity();
  cameraToScene.translation() = Eigen::Vector3d(0, 0, -1);
  scenes[0].views[0].cameraToScene = cameraToScene;
  Dataset posed("/mem", std::make_unique<MemoryBackend>(), {}, scenes);
  posed.imposters = d.imposters;

  HypothesisSet set;
  set.add(hyp(10, 0, 1, 0.9));        // right
  set.add(hyp(10, 0, 3, 0.8));        // object 3 at x = 0.6: on the imposter
  set.add(hyp(10, 0, 5, 0.7));        // object 5 at x = 1.0: nothing there
  set.add(hyp(10, 1, 3, 0.8, -0.1));  // a view without a camera pose
  NullProgress progress;
  const Evaluation e = evaluate(posed, set, MatchOptions{}, LabelSet::Original, progress);
  Counts expected{1, 2, 0, 0, 0};
  expected.onImposters = 1;
  EXPECT_EQ(e.views[0].match.counts, expected);
  EXPECT_EQ(e.views[1].match.counts.onImposters, 0);
  EXPECT_EQ(e.total.onImposters, 1);
  EXPECT_EQ(imposterAt(posed.imposters, 10, Eigen::Vector3d(0.66, 0, 0.05)), &posed.imposters[0]);
  EXPECT_EQ(imposterAt(posed.imposters, 10, Eigen::Vector3d(0.68, 0, 0.05)), nullptr);
  EXPECT_EQ(imposterAt(posed.imposters, 11, Eigen::Vector3d(0.6, 0, 0)), nullptr);
}

TEST(Evaluate, StopsWhenCancelled) {
  const Dataset d = makeDataset();
  RecordingProgress progress;
  progress.cancelAfter = 2;
  EXPECT_THROW(evaluate(d, makeHypotheses(), MatchOptions{}, LabelSet::Original, progress),
               Cancelled);
}

}  // namespace
}  // namespace gts
