// The dataset model: lazy loading through a bounded LRU cache, label names, summaries and the
// ground-truth comparison.
#include <gtest/gtest.h>

#include <atomic>
#include <thread>

#include "gts/common/error.h"
#include "gts/dataset/compare.h"
#include "gts/dataset/dataset.h"
#include "gts/dataset/summary.h"

namespace gts {
namespace {

// A backend that makes views in memory and counts how often it is asked: the Dataset's caching
// is what is under test here, not a format.
class CountingBackend : public DatasetBackend {
 public:
  std::string formatName() const override { return "memory"; }
  View loadView(const SceneInfo& scene, const ViewInfo& info) const override {
    ++loads;
    if (info.id == 99) throw Error(info.cloud, "broken view");
    View v;
    v.sceneId = scene.id;
    v.viewId = info.id;
    v.depth = cv::Mat(48, 64, CV_32F, cv::Scalar(1.0f));
    v.instances = loadInstances(scene, info);
    return v;
  }
  std::vector<GtInstance> loadInstances(const SceneInfo& scene,
                                        const ViewInfo& info) const override {
    std::vector<GtInstance> out;
    for (int k = 0; k < info.id % 3 + 1; ++k) {
      GtInstance g;
      g.objectId = k + 1;
      g.pose.translation() = Eigen::Vector3d(0.1 * k, 0.01 * scene.id, 0.8 + 0.001 * info.id);
      g.label = k == 0 ? VisibilityLabel::Visible : VisibilityLabel::FullyOccluded;
      g.visibleFraction = k == 0 ? 1.0 : 0.0;
      out.push_back(g);
    }
    return out;
  }
  Mesh loadMesh(const ObjectModel& m) const override {
    ++meshLoads;
    Mesh mesh;
    mesh.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    mesh.triangles = {{0, 1, 2}};
    if (m.id < 0) throw Error("no mesh");
    return mesh;
  }
  mutable std::atomic<int> loads{0}, meshLoads{0};
};

std::unique_ptr<Dataset> makeDataset(CountingBackend*& backend, int scenes = 3, int views = 5) {
  auto b = std::make_unique<CountingBackend>();
  backend = b.get();
  std::vector<SceneInfo> s(scenes);
  for (int i = 0; i < scenes; ++i) {
    s[i].id = i + 1;
    s[i].name = "T_0" + std::to_string(i + 1);
    for (int v = 0; v < views; ++v) {
      ViewInfo vi;
      vi.id = v;
      vi.cloud = "scene" + std::to_string(i) + "/cloud_" + std::to_string(v) + ".pcd";
      s[i].views.push_back(vi);
    }
  }
  std::vector<ObjectModel> models(2);
  models[0].id = 1;
  models[1].id = 2;
  return std::make_unique<Dataset>("/data", std::move(b), models, s);
}

TEST(Dataset, LoadsViewsLazilyAndCachesThem) {
  CountingBackend* b = nullptr;
  auto d = makeDataset(b);
  EXPECT_EQ(b->loads, 0) << "opening must not load views";
  EXPECT_EQ(d->viewCount(), 15u);
  auto v1 = d->view(0, 1);
  auto again = d->view(0, 1);
  EXPECT_EQ(v1.get(), again.get());
  EXPECT_EQ(b->loads, 1);
  EXPECT_EQ(v1->viewId, 1);
  EXPECT_EQ(v1->instances.size(), 2u);
}

TEST(Dataset, CacheIsBoundedAndEvictsLeastRecentlyUsed) {
  CountingBackend* b = nullptr;
  auto d = makeDataset(b);
  d->setCacheCapacity(3);
  for (int v = 0; v < 5; ++v)
    d->view(1, v);
  EXPECT_EQ(d->cachedViewCount(), 3u);
  EXPECT_EQ(b->loads, 5);
  d->view(1, 4);  // most recent: still cached
  EXPECT_EQ(b->loads, 5);
  d->view(1, 0);  // evicted: loaded again
  EXPECT_EQ(b->loads, 6);
  d->setCacheCapacity(1);
  EXPECT_EQ(d->cachedViewCount(), 1u);
}

TEST(Dataset, APeekLeavesTheCacheAsItWas) {
  CountingBackend* b = nullptr;
  auto d = makeDataset(b);
  d->setCacheCapacity(2);
  const auto first = d->view(1, 0);
  d->view(1, 1);
  // A walk over other views neither keeps them nor evicts the ones looked at last.
  for (int v = 2; v < 5; ++v)
    EXPECT_EQ(d->view(1, v, gts::Dataset::CacheUse::Peek)->viewId, v);
  EXPECT_EQ(d->cachedViewCount(), 2u);
  EXPECT_EQ(b->loads, 5);
  // A cached view is taken as it is, without making it the most recent: (1, 0) is still the
  // one the next load evicts.
  EXPECT_EQ(d->view(1, 0, gts::Dataset::CacheUse::Peek).get(), first.get());
  EXPECT_EQ(b->loads, 5);
  d->view(1, 2);
  d->view(1, 1);
  EXPECT_EQ(b->loads, 6);
  d->view(1, 0);
  EXPECT_EQ(b->loads, 7);
}

TEST(Dataset, OutOfRangeAndBrokenViewsThrowNamingTheFile) {
  CountingBackend* b = nullptr;
  auto d = makeDataset(b);
  EXPECT_THROW(d->view(7, 0), Error);
  EXPECT_THROW(d->view(0, 9), Error);
  std::vector<SceneInfo> s(1);
  s[0].views.resize(1);
  s[0].views[0].id = 99;
  s[0].views[0].cloud = "bad/cloud_99.pcd";
  Dataset broken("/data", std::make_unique<CountingBackend>(), {}, s);
  try {
    broken.view(0, 0);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("cloud_99.pcd"), std::string::npos);
  }
  EXPECT_EQ(broken.cachedViewCount(), 0u) << "a failed load must not be cached";
}

TEST(Dataset, ConcurrentAccessAgreesAndFillsTheCache) {
  CountingBackend* b = nullptr;
  auto d = makeDataset(b, 2, 4);
  d->setCacheCapacity(16);
  std::vector<std::thread> threads;
  std::atomic<int> mismatches{0};
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([&] {
      for (int i = 0; i < 50; ++i) {
        auto v = d->view(i % 2, (i / 2) % 4);
        if (v->viewId != (i / 2) % 4 || v->sceneId != i % 2 + 1) ++mismatches;
      }
    });
  for (auto& t : threads)
    t.join();
  EXPECT_EQ(mismatches, 0);
  EXPECT_LE(b->loads, 8 * 4);
  EXPECT_EQ(d->cachedViewCount(), 8u);
}

TEST(Dataset, MeshesAreLoadedOnceAndShared) {
  CountingBackend* b = nullptr;
  auto d = makeDataset(b);
  auto m1 = d->mesh(1);
  auto m2 = d->mesh(1);
  EXPECT_EQ(m1.get(), m2.get());
  EXPECT_EQ(b->meshLoads, 1);
  EXPECT_THROW(d->mesh(42), Error);
}

TEST(Labels, NamesRoundTripAndBadNamesThrow) {
  for (auto l : {VisibilityLabel::Unknown, VisibilityLabel::Visible, VisibilityLabel::Partial,
                 VisibilityLabel::FullyOccluded, VisibilityLabel::Ignore})
    EXPECT_EQ(visibilityLabelFromString(toString(l)), l);
  for (auto p : {Provenance::Source, Provenance::Auto, Provenance::Manual})
    EXPECT_EQ(provenanceFromString(toString(p)), p);
  EXPECT_THROW(visibilityLabelFromString("hidden"), Error);
  EXPECT_THROW(provenanceFromString(""), Error);
}

TEST(Summary, CountsInstancesAndLabels) {
  CountingBackend* b = nullptr;
  auto d = makeDataset(b, 2, 3);  // views 0,1,2 have 1,2,3 instances
  NullProgress quiet;
  const DatasetSummary s = summarizeDataset(*d, quiet);
  EXPECT_EQ(s.scenes, 2);
  EXPECT_EQ(s.views, 6);
  EXPECT_EQ(s.instances, 2 * (1 + 2 + 3));
  EXPECT_EQ(s.labels.at(VisibilityLabel::Visible), 6);
  EXPECT_EQ(s.labels.at(VisibilityLabel::FullyOccluded), 6);
  EXPECT_EQ(b->loads, 0) << "a summary reads annotations, not images";
}

TEST(Compare, EqualDatasetsAndDetectedDifferences) {
  CountingBackend* b1 = nullptr;
  CountingBackend* b2 = nullptr;
  auto a = makeDataset(b1, 2, 3);
  auto same = makeDataset(b2, 2, 3);
  NullProgress quiet;
  CompareResult r = compareGroundTruth(*a, *same, {}, quiet);
  EXPECT_TRUE(r.equal()) << r.differences.front();
  EXPECT_EQ(r.viewsCompared, 6);
  EXPECT_EQ(r.instancesCompared, 12);
  auto fewer = makeDataset(b2, 2, 2);
  r = compareGroundTruth(*a, *fewer, {}, quiet);
  EXPECT_FALSE(r.equal());
}

}  // namespace
}  // namespace gts
