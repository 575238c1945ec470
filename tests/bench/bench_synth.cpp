// Generator speed: the whole small preset (target <= 30 s), and one test view and one training
// view of the default configuration (the default dataset is ~24 x 16 test views and 35 x 37
// training views; target <= 10 min for all of it).
#include <benchmark/benchmark.h>

#include "bench_check.h"

#include <filesystem>

#include "gts/synth/generator.h"

namespace {

namespace fs = std::filesystem;
using namespace gts;
using namespace gts::synth;

void BM_SmallPreset(benchmark::State& state) {
  SynthOptions o = SynthOptions::small();
  o.force = true;
  const fs::path out = fs::temp_directory_path() / "gts_bench_synth_small";
  NullProgress progress;
  SynthSummary s;
  for (auto _ : state)
    s = gts::synthesizeDataset(o, out, progress);
  bench::check(state, s.views == o.scenes * o.viewsPerScene && s.instances > s.views,
               "the small preset made " + std::to_string(s.views) + " views and " +
                   std::to_string(s.instances) + " instances");
  state.counters["views"] = s.views;
  state.counters["instances"] = s.instances;
  fs::remove_all(out);
}
BENCHMARK(BM_SmallPreset)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

// Built once: the default catalogue (35 objects + 5 imposters with textures) takes a second or
// two and is not what these benchmarks measure.
SynthContext& defaultContext() {
  static SynthContext ctx{SynthOptions{}};
  return ctx;
}

void BM_DefaultTestView(benchmark::State& state) {
  SynthContext& ctx = defaultContext();
  const SceneLayout layout = layoutScene(ctx.options(), ctx.catalogue(), 0);
  const std::vector<RenderItem> items = ctx.sceneItems(layout);
  int instances = 0;
  for (auto _ : state) {
    const View v = ctx.testView(layout, items, 0);
    instances = static_cast<int>(v.instances.size());
    benchmark::DoNotOptimize(v.depth.data);
  }
  bench::check(state, instances > 0, "the default test view has no instances");
  state.counters["instances"] = instances;
}
BENCHMARK(BM_DefaultTestView)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_DefaultTrainingView(benchmark::State& state) {
  SynthContext& ctx = defaultContext();
  const auto poses = objectTrainingPoses(ctx.catalogue()[0], ctx.options().trainingViews);
  std::size_t objectPixels = 0;
  for (auto _ : state) {
    const TrainingViewData v = ctx.trainingView(0, 5, poses[5]);
    objectPixels = v.objectIndices.size();
    benchmark::DoNotOptimize(v.cloud.data);
  }
  bench::check(state, objectPixels > 1000,
               "the training view shows only " + std::to_string(objectPixels) + " object pixels");
}
BENCHMARK(BM_DefaultTrainingView)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

GTS_BENCHMARK_MAIN()
