// Alignment speed. Target: a Snap press well under 300 ms on a 640 x 480 view with a ~10k
// triangle mesh (it is an interactive button).
// - BM_SnapPose/<view>: snapPose of the L-shaped test object (9600 triangles) on a noisy
//   Kinect-like 640 x 480 view, from the ground truth moved 15 mm and turned 5 degrees; view 0 =
//   in full view at 0.78 m, 1 = partly behind an occluder, 2 = in full view at 0.45 m (more
//   observed points than the snap keeps). Counters: pose error before/after (mm, deg), residual
//   before/after (mm), ICP iterations, observed and model points used.
// - BM_FitPointPairs/<pairs>: fitPoseFromPointPairs on that many noisy pairs.
#include <benchmark/benchmark.h>

#include "bench_check.h"

#include <random>

#include "../core/align/align_scene.h"
#include "gts/align/icp_snap.h"
#include "gts/align/point_pairs.h"

namespace {

using namespace gts;

struct SnapViews {
  aligntest::TableScene scene{20};        // 24 * 20^2 = 9600 triangles, 0.78 m away
  aligntest::TableScene close{20, 0.45};  // the same, filling a quarter of the image
  struct Case {
    const aligntest::TableScene* scene;
    cv::Mat cloud;
  };
  Case cases[3] = {{&scene, scene.cloud(false, 7)},
                   {&scene, scene.cloud(true, 11)},
                   {&close, close.cloud(false, 5)}};
};

// Built once: the renderer and the rendered views, not measured.
SnapViews& snapViews() {
  static SnapViews* v = new SnapViews;
  return *v;
}

void BM_SnapPose(benchmark::State& state) {
  const SnapViews::Case& c = snapViews().cases[state.range(0)];
  const aligntest::TableScene& scene = *c.scene;
  const Eigen::Isometry3d start = aligntest::perturb(
      scene.truth, 0.015 * Eigen::Vector3d(1, 1, -1).normalized(), {1, 1, 0}, 5.0);
  SnapResult r;
  for (auto _ : state) {
    r = snapPose(c.cloud, *scene.object, start);
    benchmark::DoNotOptimize(r.pose);
  }
  const auto before = aligntest::poseError(start, scene.truth);
  const auto after = aligntest::poseError(r.pose, scene.truth);
  bench::check(state, after.translation <= 0.005 && after.rotationDeg <= 2,
               "snap missed the true pose: " + r.message);
  state.counters["triangles"] = static_cast<double>(scene.object->triangles.size());
  state.counters["err_before_mm"] = before.translation * 1000;
  state.counters["err_before_deg"] = before.rotationDeg;
  state.counters["err_after_mm"] = after.translation * 1000;
  state.counters["err_after_deg"] = after.rotationDeg;
  state.counters["residual_before_mm"] = r.residualBefore * 1000;
  state.counters["residual_after_mm"] = r.residualAfter * 1000;
  state.counters["iterations"] = r.iterations;
  state.counters["scene_points"] = r.scenePoints;
  state.counters["model_points"] = r.modelPoints;
}

BENCHMARK(BM_SnapPose)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_FitPointPairs(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> spread(-0.06, 0.06);
  std::normal_distribution<double> noise(0.0, 0.001);
  Eigen::Isometry3d truth = Eigen::Isometry3d::Identity();
  truth.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).matrix();
  truth.translation() = Eigen::Vector3d(0.1, -0.05, 0.8);
  std::vector<Eigen::Vector3d> model, scene;
  for (int i = 0; i < n; ++i) {
    model.emplace_back(spread(rng), spread(rng), spread(rng));
    scene.push_back(truth * model.back() + Eigen::Vector3d(noise(rng), noise(rng), noise(rng)));
  }
  PointPairFit fit;
  for (auto _ : state) {
    fit = fitPoseFromPointPairs(model, scene);
    benchmark::DoNotOptimize(fit.pose);
  }
  const double err = (fit.pose.translation() - truth.translation()).norm();
  bench::check(state, err < 0.003, "point-pair fit is " + std::to_string(err * 1000) + " mm off");
  state.counters["pairs"] = n;
  state.counters["rms_mm"] = fit.rmsError * 1000;
  state.counters["err_mm"] = (fit.pose.translation() - truth.translation()).norm() * 1000;
}
BENCHMARK(BM_FitPointPairs)->Arg(3)->Arg(6)->Arg(20)->Unit(benchmark::kMicrosecond);

}  // namespace

GTS_BENCHMARK_MAIN()
