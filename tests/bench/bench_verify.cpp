// Global hypothesis verification's cost on 640 x 480 views of one default generated scene
// (Kinect sensor model): one candidate evaluation (render the solution's depth over the region
// its hypotheses can cover, compare with the observed depth) and the whole tree search at the
// paper's 300 iterations, with 5 hypotheses per object - its true pose and 4 others 2-4 cm and
// 8-20 degrees off, confidences drawn at random so that the true one is often not the most
// confident (the true one drawn from 0.5-1, the others from 0.2-0.9). Targets: at most 3 ms per
// evaluation without physics, 1.5 s per view for the whole stage (rendering the hypotheses, the
// search). Checked, not only timed: the search keeps the true pose of at least 80 % of the
// mostly visible objects, and the true poses of all objects earn more than none.
#include <chrono>
#include <random>

#include "bench_check.h"
#include "gts/detect/depth_reward.h"
#include "gts/detect/mcts.h"
#include "gts/detect/segment.h"
#include "gts/synth/generator.h"

namespace gts {
namespace {

using namespace synth;
using Clock = std::chrono::steady_clock;

constexpr int kViews = 4;
constexpr int kHypotheses = 5;

struct Setup {
  std::vector<View> views;
  Renderer renderer;
  std::map<int, int> meshOf;  // object id -> renderer handle
  Eigen::Vector3d gravity{0, 0, -1};
};

const Setup& setup() {
  static const std::unique_ptr<Setup> s = [] {
    auto s = std::make_unique<Setup>();
    SynthContext ctx{SynthOptions{}};
    const SceneLayout layout = layoutScene(ctx.options(), ctx.catalogue(), 0);
    const std::vector<RenderItem> items = ctx.sceneItems(layout);
    for (int v = 0; v < kViews && v < int(layout.cameraToScene.size()); ++v)
      s->views.push_back(ctx.testView(layout, items, v));
    for (const ObjectSpec& o : ctx.catalogue())
      s->meshOf[o.id] = s->renderer.addMesh(o.mesh);
    return s;
  }();
  return *s;
}

Eigen::Isometry3d perturbed(const Eigen::Isometry3d& pose, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1, 1);
  const Eigen::Vector3d dir = Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized();
  const Eigen::Vector3d axis = Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized();
  const double move = 0.02 + 0.01 * (1 + u(rng)), turn = (14 + 6 * u(rng)) * M_PI / 180;
  Eigen::Isometry3d p = pose;
  p.translation() += dir * move;
  p.linear() = Eigen::AngleAxisd(turn, axis).toRotationMatrix() * pose.linear();
  return p;
}

void BM_VerifyView(benchmark::State& state) {
  const Setup& s = setup();
  std::mt19937 rng(5);
  double searchSeconds = 0, evalSeconds = 0, prepareSeconds = 0;
  int mostConfidentTrue = 0;
  int evaluations = 0, mostlyVisible = 0, kept = 0, views = 0, trueBeatsNone = 0;
  for (auto _ : state) {
    for (const View& view : s.views) {
      const Eigen::Vector3d g = view.cameraToScene->linear().transpose() * s.gravity;
      const detect::Segmentation seg =
          detect::segmentTabletop({view.color, view.cloud, view.intrinsics, g});
      // Per object: the true pose first, then the others; the region every hypothesis covers.
      std::vector<std::vector<detect::PlacedModel>> hyps;
      std::vector<std::vector<double>> conf;
      std::vector<bool> mostly;
      cv::Rect region;
      for (const GtInstance& gt : view.instances) {
        const auto mesh = s.meshOf.find(gt.objectId);
        if (mesh == s.meshOf.end() || !gt.visibleFraction || *gt.visibleFraction < 0.1) continue;
        std::vector<detect::PlacedModel> h = {{mesh->second, gt.pose}};
        for (int k = 1; k < kHypotheses; ++k)
          h.push_back({mesh->second, perturbed(gt.pose, rng)});
        // The true pose tends to be more confident, as a detector's scores make it.
        std::vector<double> c = {std::uniform_real_distribution<double>(0.5, 1.0)(rng)};
        for (int k = 1; k < kHypotheses; ++k)
          c.push_back(std::uniform_real_distribution<double>(0.2, 0.9)(rng));
        const Eigen::Vector2d at = view.intrinsics.project(gt.pose.translation());
        const cv::Rect box(int(at.x()) - 90, int(at.y()) - 150, 180, 200);
        region = region.empty() ? box : (region | box);
        hyps.push_back(std::move(h));
        conf.push_back(std::move(c));
        mostly.push_back(*gt.visibleFraction >= 0.5);
      }
      cv::Mat observed;
      view.depth.convertTo(observed, CV_32F);
      const auto t = Clock::now();
      detect::DepthReward reward(s.renderer, view.intrinsics, observed,
                                 seg.hasPlane ? std::optional(seg.plane) : std::nullopt, region,
                                 {detect::RewardKind::Delta1, 0.01});
      std::vector<std::vector<int>> handles;
      for (const auto& h : hyps) {
        handles.emplace_back();
        for (const detect::PlacedModel& m : h)
          handles.back().push_back(reward.add(m));
      }
      const double prepared = std::chrono::duration<double>(Clock::now() - t).count();
      double spent = 0;
      auto evaluate = [&](const detect::Solution& sol) {
        std::vector<int> active;
        for (std::size_t c = 0; c < sol.size(); ++c)
          if (sol[c] >= 0) active.push_back(handles[c][std::size_t(sol[c])]);
        const auto t = Clock::now();
        const double r = reward.reward(active);
        spent += std::chrono::duration<double>(Clock::now() - t).count();
        return r;
      };
      detect::MctsParams p;
      p.augmentConfidence = INFINITY;
      const detect::MctsResult r = detect::searchHypotheses(conf, evaluate, p);
      searchSeconds += std::chrono::duration<double>(Clock::now() - t).count();
      prepareSeconds += prepared;
      evalSeconds += spent;
      for (std::size_t c = 0; c < conf.size(); ++c)
        if (mostly[c])
          mostConfidentTrue += std::max_element(conf[c].begin(), conf[c].end()) == conf[c].begin();
      evaluations += r.evaluations;
      for (std::size_t c = 0; c < conf.size(); ++c)
        if (mostly[c]) ++mostlyVisible, kept += r.solution[c] == 0;
      trueBeatsNone +=
          evaluate(detect::Solution(conf.size(), 0)) > evaluate(detect::Solution(conf.size(), -1));
      ++views;
    }
  }
  state.counters["ms_per_evaluation"] = 1e3 * evalSeconds / std::max(1, evaluations);
  state.counters["s_per_view"] = searchSeconds / std::max(1, views);
  state.counters["evaluations_per_view"] = double(evaluations) / std::max(1, views);
  state.counters["true_pose_kept"] = double(kept) / std::max(1, mostlyVisible);
  state.counters["true_pose_most_confident"] =
      double(mostConfidentTrue) / std::max(1, mostlyVisible);
  state.counters["ms_rendering_hypotheses"] = 1e3 * prepareSeconds / std::max(1, views);
  bench::check(state, 10 * kept >= 8 * mostlyVisible,
               "the search kept the true pose of only " + std::to_string(kept) + " of " +
                   std::to_string(mostlyVisible) + " mostly visible objects");
  bench::check(state, trueBeatsNone == views,
               "the true poses earned less than no object in " +
                   std::to_string(views - trueBeatsNone) + " views");
  bench::check(state, evalSeconds / std::max(1, evaluations) <= 0.003,
               "one evaluation takes more than 3 ms");
  bench::check(state, searchSeconds / std::max(1, views) <= 1.5,
               "the search takes more than 1.5 s per view");
}
BENCHMARK(BM_VerifyView)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

}  // namespace
}  // namespace gts

GTS_BENCHMARK_MAIN();
