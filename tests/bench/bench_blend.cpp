// Training blending: simulated occlusions of the default generator's objects (trained once from
// their 37 training views, not timed) rendered through the Kinect sensor model and run through
// the detector, then the two ranking SVMs, on 2 cores as `gtstudio-cli train --blender` runs
// them. 10 objects are simulated with the default 10 views x 8 occlusions each; the figure that
// counts is the projection to 35 objects (2,800 occlusions), whose target is at most 2 minutes.
// Checked, not only timed: the true object is among the candidates of most occluded clusters,
// and both blenders rank it first in most of them.
#include <chrono>

#include "bench_check.h"
#include "gts/common/parallel.h"
#include "gts/detect/blend.h"
#include "gts/detect/occlusions.h"
#include "gts/detect/training.h"
#include "gts/synth/camera_poses.h"
#include "gts/synth/generator.h"

namespace gts {
namespace {

using namespace synth;
using Clock = std::chrono::steady_clock;

constexpr int kObjects = 10;
constexpr int kPaperObjects = 35;

struct Setup {
  detect::ModelSet models;
  std::map<int, std::shared_ptr<const Mesh>> meshes;
};

const Setup& setup() {
  static const Setup s = [] {
    Setup s;
    SynthContext ctx{SynthOptions{}};
    s.models.inputHash = "bench";
    s.models.objects.resize(kObjects);
    parallelFor(0, kObjects, [&](std::size_t o) {
      const ObjectSpec& spec = ctx.catalogue()[o];
      detect::ObjectTrainer trainer(spec.id, spec.name, {});
      const auto poses = objectTrainingPoses(spec, ctx.options().trainingViews);
      for (std::size_t v = 0; v < poses.size(); ++v)
        trainer.add(ctx.trainingView(int(o), int(v), poses[v]));
      s.models.objects[o] = trainer.finish();
    });
    for (int o = 0; o < kObjects; ++o)
      s.meshes[ctx.catalogue()[std::size_t(o)].id] = ctx.catalogue()[std::size_t(o)].mesh;
    return s;
  }();
  return s;
}

void BM_TrainBlender(benchmark::State& state) {
  const Setup& s = setup();
  const detect::Detector detector(s.models);
  const detect::OcclusionParams params;
  detect::OcclusionRun run;
  detect::BlenderSet blenders;
  double svmSeconds = 0;
  for (auto _ : state) {
    NullProgress progress;
    run = detect::simulateOcclusions([&](int id) { return s.meshes.at(id); }, detector, params,
                                     progress);
    const auto t = Clock::now();
    for (detect::BlendMethod m :
         {detect::BlendMethod::Scores, detect::BlendMethod::ScoresAndMetafeatures})
      (m == detect::BlendMethod::Scores ? blenders.scores : blenders.scoresAndMetafeatures) =
          detect::trainBlender(m, detect::blendExamples(m, run.samples));
    svmSeconds = std::chrono::duration<double>(Clock::now() - t).count();
  }
  const int n = int(run.samples.size());
  int withTruth = 0;
  for (const detect::OcclusionSample& x : run.samples)
    withTruth += x.truth() >= 0;
  const double perOcclusion = run.seconds / std::max(1, n);
  const double projected =
      perOcclusion * kPaperObjects * params.viewsPerObject * params.occlusionsPerView +
      svmSeconds * kPaperObjects / kObjects;
  state.counters["occlusions"] = n;
  state.counters["ms_per_occlusion"] = 1e3 * perOcclusion;
  state.counters["render_share"] = run.renderSeconds / (run.renderSeconds + run.detectSeconds);
  state.counters["features_share"] = run.stages.features / run.detectSeconds;
  state.counters["ransac_share"] = run.stages.pose / run.detectSeconds;
  state.counters["verify_share"] = run.stages.verification / run.detectSeconds;
  state.counters["svm_s"] = svmSeconds;
  state.counters["s_for_35_objects"] = projected;
  state.counters["truth_candidate"] = double(withTruth) / std::max(1, n);
  state.counters["acc_blending"] = blenders.scores.trainingAccuracy;
  state.counters["acc_blending_mf"] = blenders.scoresAndMetafeatures.trainingAccuracy;
  const int expected = kObjects * params.viewsPerObject * params.occlusionsPerView;
  bench::check(state, 10 * n >= 9 * expected,
               "only " + std::to_string(n) + " of " + std::to_string(expected) +
                   " occlusions could be placed");
  bench::check(state, 20 * withTruth >= 17 * n,
               "the true object is a candidate in only " + std::to_string(withTruth) + " of " +
                   std::to_string(n) + " occluded clusters");
  for (const detect::Blender* b : {&blenders.scores, &blenders.scoresAndMetafeatures})
    bench::check(state, b->trainingAccuracy >= 0.8,
                 std::string(detect::toString(b->method)) + " ranks the true object first in " +
                     std::to_string(b->trainingAccuracy) + " of the examples (under 0.8)");
  bench::check(state, projected <= 120.0,
               "training the blender for 35 objects would take " + std::to_string(projected) +
                   " s (more than 2 minutes)");
}
BENCHMARK(BM_TrainBlender)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

}  // namespace
}  // namespace gts

GTS_BENCHMARK_MAIN();
