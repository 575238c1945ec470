// Global hypothesis verification's cost on 640 x 480 views of one default generated scene
// (Kinect sensor model): one candidate evaluation (render the solution's depth over the region
// its hypotheses can cover, compare with the observed depth) and the whole tree search at the
// paper's 300 iterations, with 5 hypotheses per object - its true pose and 4 others 2-4 cm and
// 8-20 degrees off, confidences drawn at random so that the true one is often not the most
// confident (the true one drawn from 0.5-1, the others from 0.2-0.9). Targets: at most 3 ms per
// evaluation without physics and 10 ms with it (settle the solution's hypotheses together, render,
// compare), 1.5 s per view for the whole stage (rendering the hypotheses, the search). Checked,
// not only timed: the search keeps the true pose of at least 80 % of the mostly visible objects,
// the true poses of all objects earn more than none, and physics moves a true pose that rests on
// the table by less than 3 mm (median).
// With physics each hypothesis is held by 20 correspondences of the true pose (mesh vertices seen
// with 2 mm of noise), those its pose explains within 1 cm being its anchors.
#include <chrono>
#include <random>

#include "bench_check.h"
#include "gts/detect/depth_reward.h"
#include "gts/detect/mcts.h"
#include "gts/detect/segment.h"
#include "gts/detect/settled_reward.h"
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
  std::map<int, detect::ConvexParts> partsOf;
  std::map<int, std::shared_ptr<const Mesh>> meshes;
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
    for (const ObjectSpec& o : ctx.catalogue()) {
      s->meshOf[o.id] = s->renderer.addMesh(o.mesh);
      s->meshes[o.id] = o.mesh;
      s->partsOf[o.id] = detect::decompose(*o.mesh);  // what the verifier does once per model set
    }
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

// One view's hypotheses: per object, its true pose first, then the others.
struct ViewHypotheses {
  std::vector<std::vector<detect::PlacedModel>> hyps;
  std::vector<std::vector<int>> objects;  // object id per hypothesis
  std::vector<std::vector<double>> conf;
  std::vector<bool> mostly;  // at least half visible
  std::vector<std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>>> seen;  // per object
  cv::Rect region;  // what every hypothesis can cover
};

ViewHypotheses hypothesesOf(const Setup& s, const View& view, std::mt19937& rng) {
  ViewHypotheses out;
  std::normal_distribution<double> noise(0, 0.002);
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
    out.region = out.region.empty() ? box : (out.region | box);
    out.hyps.push_back(std::move(h));
    out.objects.emplace_back(kHypotheses, gt.objectId);
    out.conf.push_back(std::move(c));
    out.mostly.push_back(*gt.visibleFraction >= 0.5);
    const Mesh& m = *s.meshes.at(gt.objectId);
    std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> seen;
    for (std::size_t i = 0; i < m.vertices.size() && seen.size() < 20;
         i += std::max<std::size_t>(1, m.vertices.size() / 20)) {
      const Eigen::Vector3d v = m.vertices[i].cast<double>();
      seen.emplace_back(v, gt.pose * v + Eigen::Vector3d(noise(rng), noise(rng), noise(rng)));
    }
    out.seen.push_back(std::move(seen));
  }
  return out;
}

void runVerification(benchmark::State& state, bool physics) {
  const Setup& s = setup();
  std::mt19937 rng(5);
  double searchSeconds = 0, evalSeconds = 0, prepareSeconds = 0, fullSeconds = 0;
  int mostConfidentTrue = 0, fullEvaluations = 0, simulations = 0;
  int evaluations = 0, mostlyVisible = 0, kept = 0, views = 0, trueBeatsNone = 0;
  std::vector<double> trueMoved;  // metres a kept true pose moved by settling
  for (auto _ : state) {
    for (const View& view : s.views) {
      const Eigen::Vector3d g = view.cameraToScene->linear().transpose() * s.gravity;
      const detect::Segmentation seg =
          detect::segmentTabletop({view.color, view.cloud, view.intrinsics, g});
      const std::optional<Eigen::Vector4d> plane =
          seg.hasPlane ? std::optional(seg.plane) : std::nullopt;
      const ViewHypotheses vh = hypothesesOf(s, view, rng);
      cv::Mat observed;
      view.depth.convertTo(observed, CV_32F);
      const auto t = Clock::now();
      detect::DepthReward reward(s.renderer, view.intrinsics, observed, plane, vh.region,
                                 {detect::RewardKind::Delta1, 0.01});
      std::optional<detect::SettledReward> settled;
      if (physics) settled.emplace(reward, plane, detect::PhysicsParams{});
      std::vector<std::vector<int>> handles;
      for (std::size_t c = 0; c < vh.hyps.size(); ++c) {
        handles.emplace_back();
        for (std::size_t k = 0; k < vh.hyps[c].size(); ++k) {
          const detect::PlacedModel& m = vh.hyps[c][k];
          handles.back().push_back(
              settled ? settled->add({m.mesh, &s.partsOf.at(vh.objects[c][k]), m.pose,
                                      detect::anchorsFrom(vh.seen[c], m.pose, 0.01)})
                      : reward.add(m));
        }
      }
      const double prepared = std::chrono::duration<double>(Clock::now() - t).count();
      double spent = 0;
      const auto activeOf = [&](const detect::Solution& sol) {
        std::vector<int> active;
        for (std::size_t c = 0; c < sol.size(); ++c)
          if (sol[c] >= 0) active.push_back(handles[c][std::size_t(sol[c])]);
        return active;
      };
      auto evaluate = [&](const detect::Solution& sol) {
        const auto t = Clock::now();
        const double r = settled ? settled->reward(activeOf(sol)) : reward.reward(activeOf(sol));
        spent += std::chrono::duration<double>(Clock::now() - t).count();
        return r;
      };
      detect::MctsParams p;
      p.augmentConfidence = INFINITY;
      const detect::MctsResult r = detect::searchHypotheses(vh.conf, evaluate, p);
      searchSeconds += std::chrono::duration<double>(Clock::now() - t).count();
      prepareSeconds += prepared;
      evalSeconds += spent;
      if (settled) simulations += settled->simulations();
      evaluations += r.evaluations;
      for (std::size_t c = 0; c < vh.conf.size(); ++c) {
        if (!vh.mostly[c]) continue;
        mostConfidentTrue +=
            std::max_element(vh.conf[c].begin(), vh.conf[c].end()) == vh.conf[c].begin();
        ++mostlyVisible;
        kept += r.solution[c] == 0;
      }
      trueBeatsNone += evaluate(detect::Solution(vh.conf.size(), 0)) >
                       evaluate(detect::Solution(vh.conf.size(), -1));
      // One evaluation from nothing (no reuse): settle the whole solution together, render it,
      // compare.
      std::vector<detect::PlacedModel> models;
      std::vector<detect::PhysicsBody> bodies;
      std::vector<std::size_t> clusterOf;
      for (std::size_t c = 0; c < r.solution.size(); ++c) {
        if (r.solution[c] < 0) continue;
        const detect::PlacedModel& m = vh.hyps[c][std::size_t(r.solution[c])];
        models.push_back(m);
        clusterOf.push_back(c);
        if (physics)
          bodies.push_back({&s.partsOf.at(vh.objects[c][0]), m.pose,
                            detect::anchorsFrom(vh.seen[c], m.pose, 0.01)});
      }
      const auto full = Clock::now();
      if (physics) {
        const std::vector<Eigen::Isometry3d> poses = detect::settle(bodies, plane);
        for (std::size_t i = 0; i < models.size(); ++i) {
          if (r.solution[clusterOf[i]] == 0)
            trueMoved.push_back((poses[i].translation() - models[i].pose.translation()).norm());
          models[i].pose = poses[i];
        }
      }
      benchmark::DoNotOptimize(reward(models));
      fullSeconds += std::chrono::duration<double>(Clock::now() - full).count();
      ++fullEvaluations;
      ++views;
    }
  }
  const double perEvaluation = evalSeconds / std::max(1, evaluations);
  const double perFull = fullSeconds / std::max(1, fullEvaluations);
  state.counters["ms_per_evaluation"] = 1e3 * perEvaluation;
  state.counters["ms_per_evaluation_without_reuse"] = 1e3 * perFull;
  state.counters["s_per_view"] = searchSeconds / std::max(1, views);
  state.counters["evaluations_per_view"] = double(evaluations) / std::max(1, views);
  state.counters["true_pose_kept"] = double(kept) / std::max(1, mostlyVisible);
  state.counters["true_pose_most_confident"] =
      double(mostConfidentTrue) / std::max(1, mostlyVisible);
  state.counters["ms_preparing_hypotheses"] = 1e3 * prepareSeconds / std::max(1, views);
  bench::check(state, 10 * kept >= 8 * mostlyVisible,
               "the search kept the true pose of only " + std::to_string(kept) + " of " +
                   std::to_string(mostlyVisible) + " mostly visible objects");
  bench::check(state, trueBeatsNone == views,
               "the true poses earned less than no object in " +
                   std::to_string(views - trueBeatsNone) + " views");
  const double bound = physics ? 0.010 : 0.003;
  // The bound is on the evaluations the search makes, which reuse what was rendered (and
  // settled) before, as the issue asks; one from nothing is reported beside it.
  bench::check(state, perEvaluation <= bound,
               "one evaluation takes more than " + std::to_string(int(bound * 1e3)) + " ms");
  bench::check(state, searchSeconds / std::max(1, views) <= 1.5,
               "the search takes more than 1.5 s per view");
  if (physics) {
    state.counters["simulations_per_view"] = double(simulations) / std::max(1, views);
    std::sort(trueMoved.begin(), trueMoved.end());
    const double median = trueMoved.empty() ? INFINITY : trueMoved[trueMoved.size() / 2];
    state.counters["mm_true_pose_moved_median"] = 1e3 * median;
    bench::check(
        state, median < 0.003,
        "settling moved the kept true poses by " + std::to_string(1e3 * median) + " mm (median)");
  }
}

void BM_VerifyView(benchmark::State& state) {
  runVerification(state, false);
}
void BM_VerifyViewWithPhysics(benchmark::State& state) {
  runVerification(state, true);
}
BENCHMARK(BM_VerifyView)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();
BENCHMARK(BM_VerifyViewWithPhysics)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

}  // namespace
}  // namespace gts

GTS_BENCHMARK_MAIN();
