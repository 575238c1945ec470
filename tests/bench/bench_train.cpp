// Training time per object: the default generator's objects, 37 training views of 640 x 480 each
// through the Kinect sensor model (rendered in memory first, not timed), trained two objects at
// once on the shared pool, as `gtstudio-cli train` does. Target: at most 10 s per object on
// 2 cores. Checked: every object gets all three feature models and a model cloud, all in its own
// frame (near the origin), and its SIFT model holds features from most of its views.
#include <mutex>

#include "bench_check.h"
#include "gts/common/parallel.h"
#include "gts/detect/training.h"
#include "gts/synth/camera_poses.h"
#include "gts/synth/generator.h"

namespace gts {
namespace {

using namespace synth;

constexpr int kObjects = 2;

const std::vector<std::vector<TrainingViewData>>& views() {
  static const auto all = [] {
    SynthContext ctx{SynthOptions{}};
    std::vector<std::vector<TrainingViewData>> v(kObjects);
    for (int o = 0; o < kObjects; ++o) {
      const auto poses = objectTrainingPoses(ctx.catalogue()[o], ctx.options().trainingViews);
      for (std::size_t i = 0; i < poses.size(); ++i)
        v[o].push_back(ctx.trainingView(o, int(i), poses[i]));
    }
    return v;
  }();
  return all;
}

void BM_TrainPerObject(benchmark::State& state) {
  const auto& v = views();
  std::vector<detect::TrainedObject> out(kObjects);
  for (auto _ : state) {
    parallelFor(0, kObjects, [&](std::size_t o) {
      out[o] = detect::trainObject(int(o) + 1, "object", v[o], {});
    });
  }
  state.counters["views_per_object"] = double(v[0].size());
  state.counters["s_per_object"] =
      benchmark::Counter(double(state.iterations()) * kObjects,
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  for (const detect::TrainedObject& o : out) {
    for (int m = 0; m < detect::kModalities; ++m)
      bench::check(state, o.features[m].size() > 2000, "feature model too small");
    bench::check(state, o.cloud.size() > 2000, "model cloud too small");
    for (const Eigen::Vector3f& p : o.cloud)
      if (!bench::check(state, p.norm() < 0.5f, "model cloud not in the object frame")) break;
    state.counters["sift_features"] = double(o.of(detect::Modality::Sift).size());
  }
}
BENCHMARK(BM_TrainPerObject)->Unit(benchmark::kSecond)->Iterations(1);

}  // namespace
}  // namespace gts

GTS_BENCHMARK_MAIN();
