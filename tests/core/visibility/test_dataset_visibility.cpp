// The whole-dataset run on an in-memory dataset of analytic views: every view computed on a
// pool of threads, objects without a mesh skipped, accuracy against exact fractions, cancel,
// errors, and auto labels that leave Manual ones alone.
#include <gtest/gtest.h>

#include <atomic>

#include "gts/common/error.h"
#include "gts/visibility/accuracy.h"
#include "gts/visibility/dataset_visibility.h"
#include "visibility_fixture.h"

namespace gts {
namespace {

using test::at;

// Six views of a box (object 1, 1.0 m) sliding across a box behind it (object 2, 1.5 m), from
// hiding it fully to not at all, plus object 3, which has no mesh. Observed depth is the exact
// render; each instance's source fraction is the exact one.
class MemoryBackend : public DatasetBackend {
 public:
  static constexpr int kViews = 6;
  int failingView = -1;

  std::string formatName() const override { return "memory"; }
  View loadView(const SceneInfo&, const ViewInfo& info) const override {
    if (info.id == failingView) throw Error(info.cloud, "unreadable cloud");
    View v;
    v.sceneId = 1;
    v.viewId = info.id;
    v.intrinsics = CameraIntrinsics{};
    v.instances = loadInstances({}, info);
    const RenderOutput r = scene_.renderer.render(
        v.intrinsics, {{scene_.box, v.instances[0].pose}, {scene_.box, v.instances[1].pose}});
    v.depth = r.depth;
    for (int k = 0; k < 2; ++k) {
      const int alone = cv::countNonZero(
          scene_.renderer.render(v.intrinsics, {{scene_.box, v.instances[k].pose}}).depth > 0);
      v.instances[k].visibleFraction = double(cv::countNonZero(r.instanceId == k)) / alone;
    }
    return v;
  }
  std::vector<GtInstance> loadInstances(const SceneInfo&, const ViewInfo& info) const override {
    std::vector<GtInstance> out(3);
    out[0].objectId = 1;
    out[0].pose = at(0.025 * info.id, 0, 1.0);
    out[1].objectId = 2;
    out[1].pose = at(0, 0, 1.5);
    out[1].provenance = info.id == 2 ? Provenance::Manual : Provenance::Source;
    out[1].label = VisibilityLabel::Ignore;
    out[2].objectId = 3;
    out[2].pose = at(0.2, 0.1, 1.2);
    out[2].visibleFraction = 1.0;
    return out;
  }
  Mesh loadMesh(const ObjectModel& model) const override {
    if (model.id == 3) throw Error("object_03: no mesh file");
    return *scene_.renderer.mesh(scene_.box);
  }

 private:
  test::BoxScene scene_;
};

std::unique_ptr<Dataset> makeDataset(int failingView = -1) {
  auto backend = std::make_unique<MemoryBackend>();
  backend->failingView = failingView;
  std::vector<ObjectModel> models(3);
  for (int i = 0; i < 3; ++i) {
    models[i].id = i + 1;
    models[i].name = "object_0" + std::to_string(i + 1);
  }
  SceneInfo scene;
  scene.id = 1;
  scene.name = "T_01";
  for (int v = 0; v < MemoryBackend::kViews; ++v) {
    ViewInfo info;
    info.id = v;
    info.cloud = "cloud_" + std::to_string(v) + ".pcd";
    scene.views.push_back(info);
  }
  return std::make_unique<Dataset>("/memory", std::move(backend), models,
                                   std::vector<SceneInfo>{scene});
}

// Reports are recorded; cancelled() turns true on its n-th call (never when n = 0). Views run in
// parallel and ask cancelled() from several workers at once (progress.h), so the count is atomic.
class ScriptedProgress : public ProgressSink {
 public:
  explicit ScriptedProgress(int cancelOnCall = 0) : cancelOnCall_(cancelOnCall) {}
  void report(double fraction, const std::string&) override { last = fraction; }
  bool cancelled() const override { return cancelOnCall_ > 0 && ++calls_ >= cancelOnCall_; }
  double last = -1;

 private:
  int cancelOnCall_;
  mutable std::atomic<int> calls_{0};
};

TEST(DatasetVisibility, EveryViewComputedAndObjectsWithoutMeshSkipped) {
  const auto dataset = makeDataset();
  ScriptedProgress progress;
  const DatasetVisibility r = computeDatasetVisibility(*dataset, {}, progress);
  EXPECT_DOUBLE_EQ(progress.last, 1.0);
  ASSERT_EQ(r.views.size(), 6u);
  EXPECT_EQ(r.instanceCount(), 12);
  ASSERT_EQ(r.notes.size(), 1u);
  EXPECT_NE(r.notes[0].find("object 3"), std::string::npos) << r.notes[0];
  for (const ViewResult& v : r.views) {
    ASSERT_EQ(v.instances.size(), 3u);
    EXPECT_FALSE(v.instances[2].computed);
    EXPECT_DOUBLE_EQ(*v.instances[2].sourceFraction, 1.0);
    const InstanceResult& back = v.instances[1];
    ASSERT_TRUE(back.computed);
    EXPECT_DOUBLE_EQ(back.fraction, *back.sourceFraction) << "noise-free: exact";
    EXPECT_DOUBLE_EQ(back.fraction, back.occluderAwareFraction) << "the default rule";
    EXPECT_EQ(back.fractionAtDelta.size(), 4u);
    EXPECT_EQ(back.autoLabel, LabelPolicy{}.labelFor(back.fraction));
  }
  EXPECT_DOUBLE_EQ(r.views[0].instances[1].fraction, 0.0);
  EXPECT_EQ(r.views[0].instances[1].autoLabel, VisibilityLabel::FullyOccluded);
  EXPECT_DOUBLE_EQ(r.views[5].instances[1].fraction, 1.0);

  const AccuracyReport a = scoreAccuracy(r);
  EXPECT_EQ(a.instances, 12);
  EXPECT_LT(a.occluderAware.meanAbsError, 1e-12);
  EXPECT_EQ(a.occluderAware.fullyOccluded.truePositive, 1);
  EXPECT_EQ(a.occluderAware.fullyOccluded.trueNegative, 11);
  EXPECT_TRUE(a.allMet());
  int confusion = 0;
  for (const auto& entry : a.occluderAware.labelConfusion)
    confusion += entry.second;
  EXPECT_EQ(confusion, 12);
}

TEST(DatasetVisibility, SameResultWhateverTheThreadCount) {
  const auto dataset = makeDataset();
  NullProgress progress;
  DatasetVisibilityOptions one, many;
  one.threads = 1;
  many.threads = 4;
  const DatasetVisibility a = computeDatasetVisibility(*dataset, one, progress);
  const DatasetVisibility b = computeDatasetVisibility(*dataset, many, progress);
  EXPECT_EQ(a.threads, 1);
  EXPECT_EQ(b.threads, 4);
  for (std::size_t v = 0; v < a.views.size(); ++v)
    for (std::size_t i = 0; i < 3; ++i) {
      const InstanceResult &x = a.views[v].instances[i], &y = b.views[v].instances[i];
      EXPECT_EQ(x.bop.pxCountVisib, y.bop.pxCountVisib);
      EXPECT_EQ(x.fraction, y.fraction);
      EXPECT_EQ(x.fractionAtDelta, y.fractionAtDelta);
      EXPECT_EQ(x.autoLabel, y.autoLabel);
      EXPECT_EQ(x.needsReview, y.needsReview);
    }
}

TEST(DatasetVisibility, CancelEndsInCancelledNotAPartialResult) {
  const auto dataset = makeDataset();
  ScriptedProgress atStart(1), whileRunning(2);
  EXPECT_THROW(computeDatasetVisibility(*dataset, {}, atStart), Cancelled);
  EXPECT_THROW(computeDatasetVisibility(*dataset, {}, whileRunning), Cancelled);
}

TEST(DatasetVisibility, AViewThatCannotBeLoadedFailsTheRunNamingItsFile) {
  const auto dataset = makeDataset(3);
  NullProgress progress;
  try {
    computeDatasetVisibility(*dataset, {}, progress);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("cloud_3.pcd"), std::string::npos) << e.what();
  }
  DatasetVisibilityOptions bad;
  bad.delta = 0;
  EXPECT_THROW(computeDatasetVisibility(*makeDataset(), bad, progress), Error);
  bad = DatasetVisibilityOptions{};
  bad.policy.partialBelow = 2;
  EXPECT_THROW(computeDatasetVisibility(*makeDataset(), bad, progress), Error);
}

TEST(DatasetVisibility, AutoLabelsLeaveManualOnesAndUncomputedOnesAlone) {
  const auto dataset = makeDataset();
  NullProgress progress;
  const DatasetVisibility r = computeDatasetVisibility(*dataset, {}, progress);
  for (std::size_t v = 0; v < r.views.size(); ++v) {
    std::vector<GtInstance> instances = dataset->instances(0, v);
    const int changed = applyAutoLabels(instances, r.views[v], r.options.policy);
    const bool manual = v == 2;
    EXPECT_EQ(changed, manual ? 1 : 2);
    EXPECT_EQ(instances[1].provenance, manual ? Provenance::Manual : Provenance::Auto);
    EXPECT_EQ(instances[1].label,
              manual ? VisibilityLabel::Ignore : r.views[v].instances[1].autoLabel);
    EXPECT_EQ(instances[2].provenance, Provenance::Source) << "no mesh: not computed";
    instances.pop_back();
    EXPECT_THROW(applyAutoLabels(instances, r.views[v], r.options.policy), Error);
  }
}

}  // namespace
}  // namespace gts
