// Visibility speed. Targets: all instances of one 640 x 480 view in <= 30 ms; the whole default
// synthetic dataset (368 views) in a few seconds.
// - BM_DefaultView/<scene>/<render threads>: computeVisibility for every instance of view 0 of a
// default-preset
//   scene (rendered in memory by the generator, with its sensor model), with the sensitivity
//   deltas, as the dataset run does; scene 0 and the busiest of the 24 scenes (-1), rendering
//   on all cores (0) and on one (1, as each worker of a dataset run does).
// - BM_DemoDataset: computeDatasetVisibility over the demo preset written to a temp folder
//   (loading included), with views/s and the time extrapolated to the default's 368 views.
// - BM_DatasetAt: the same over the dataset in $GTS_BENCH_DATASET, only when that is set (e.g.
//   to a default one made by `gtstudio-cli synth --out DIR`).
#include <benchmark/benchmark.h>

#include "bench_check.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>

#include "gts/io/open_dataset.h"
#include "gts/synth/generator.h"
#include "gts/visibility/accuracy.h"
#include "gts/visibility/dataset_visibility.h"

namespace {

namespace fs = std::filesystem;
using namespace gts;
using namespace gts::synth;

struct DefaultViews {
  SynthContext ctx{SynthOptions{}};
  std::vector<View> views;  // view 0 of every scene
  std::vector<std::vector<int>> meshes;
  int busiest = 0;
  DefaultViews() {
    std::map<int, int> meshOfObject;
    for (std::size_t c = 0; c < ctx.catalogue().size(); ++c)
      meshOfObject[ctx.catalogue()[c].id] = ctx.meshOf(static_cast<int>(c));
    for (int s = 0; s < ctx.options().scenes; ++s) {
      const SceneLayout layout = layoutScene(ctx.options(), ctx.catalogue(), s);
      views.push_back(ctx.testView(layout, ctx.sceneItems(layout), 0));
      std::vector<int> handles;
      for (const GtInstance& g : views.back().instances)
        handles.push_back(meshOfObject.at(g.objectId));
      meshes.push_back(handles);
      if (views.back().instances.size() > views[busiest].instances.size()) busiest = s;
    }
  }
};

// Built once: the catalogue and 24 rendered views take a few seconds and are not measured.
DefaultViews& defaultViews() {
  static DefaultViews* d = new DefaultViews;
  return *d;
}

void BM_DefaultView(benchmark::State& state) {
  DefaultViews& d = defaultViews();
  const int s = state.range(0) < 0 ? d.busiest : static_cast<int>(state.range(0));
  VisibilityOptions o;
  o.keepMasks = false;
  o.sensitivityDeltas = defaultSensitivityDeltas();
  o.renderThreads = static_cast<int>(state.range(1));
  double maxError = 0;
  for (auto _ : state) {
    const ViewVisibility v = computeVisibility(d.ctx.renderer(), d.views[s], d.meshes[s], o);
    benchmark::DoNotOptimize(v.instances.data());
    maxError = 0;
    for (std::size_t i = 0; i < v.instances.size(); ++i)
      maxError = std::max(maxError, std::abs(v.instances[i].occluderAwareFraction -
                                             *d.views[s].instances[i].visibleFraction));
  }
  // The generator's exact fractions: the occluder-aware rule is within a few percent of each.
  bench::check(state, maxError < 0.1,
               "a computed fraction is " + std::to_string(maxError) + " off the exact one");
  state.counters["max_error"] = maxError;
  state.counters["scene"] = s;
  state.counters["render_threads"] = static_cast<double>(state.range(1));
  state.counters["instances"] = static_cast<double>(d.views[s].instances.size());
}
BENCHMARK(BM_DefaultView)
    ->Args({0, 0})
    ->Args({-1, 0})
    ->Args({-1, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void runDataset(benchmark::State& state, const fs::path& root) {
  const auto dataset = openDataset(root);
  NullProgress progress;
  DatasetVisibilityOptions o;
  DatasetVisibility r;
  for (auto _ : state)
    r = computeDatasetVisibility(*dataset, o, progress);
  const AccuracyReport accuracy = scoreAccuracy(r);
  if (accuracy.instances > 0)  // a dataset with exact fractions of its own
    bench::check(state, accuracy.occluderAware.meanAbsError < 0.01,
                 "mean absolute error " + std::to_string(accuracy.occluderAware.meanAbsError));
  bench::check(state, r.instanceCount() > 0 && r.skippedInstanceCount() == 0,
               std::to_string(r.skippedInstanceCount()) + " instances not computed");
  const double views = static_cast<double>(r.views.size());
  state.counters["views"] = views;
  state.counters["instances"] = r.instanceCount();
  state.counters["views_per_s"] = views / r.seconds;
  state.counters["s_for_368_views"] = 368.0 * r.seconds / views;
}

// The demo preset, written once per process to a temp folder that is removed at exit.
struct DemoDataset {
  fs::path root = fs::temp_directory_path() / "gts_bench_visibility_demo";
  DemoDataset() {
    SynthOptions o = SynthOptions::preset("demo");
    o.force = true;
    NullProgress progress;
    synthesizeDataset(o, root, progress);
  }
  ~DemoDataset() {
    std::error_code ignored;
    fs::remove_all(root, ignored);
  }
};

void BM_DemoDataset(benchmark::State& state) {
  static const DemoDataset demo;
  runDataset(state, demo.root);
}
BENCHMARK(BM_DemoDataset)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

}  // namespace

// BENCHMARK_MAIN, plus BM_DatasetAt when $GTS_BENCH_DATASET names a dataset (registered only
// then, so that a plain run has nothing to skip).
int main(int argc, char** argv) {
  if (const char* root = std::getenv("GTS_BENCH_DATASET"))
    benchmark::RegisterBenchmark("BM_DatasetAt",
                                 [root](benchmark::State& state) { runDataset(state, root); })
        ->Unit(benchmark::kSecond)
        ->Iterations(1)
        ->UseRealTime();
  return bench::runBenchmarks(argc, argv);
}
