// Detection time per view, by stage as in the paper's Table VIII, with 10, 20 and 35 trained
// objects: the default generator's objects, each trained from its 37 training views (rendered
// and trained once, not timed), and 640 x 480 test views of one default scene through the
// Kinect sensor model, two views at once on 2 cores as `gtstudio-cli detect` runs them.
// Targets: at most 2 s per view with 35 objects; the 35-object time at most twice the
// 10-object time. Checked, not only timed: the detector declares at least half of the scene's
// mostly visible objects at their pose (within 3 cm), at most a quarter of its detections are
// wrong, and no stage keeps a Cancel waiting 200 ms or more.
#include <algorithm>
#include <chrono>
#include <map>
#include <mutex>
#include <set>
#include <thread>

#include "bench_check.h"
#include "gts/common/parallel.h"
#include "gts/detect/detector.h"
#include "gts/detect/training.h"
#include "gts/synth/camera_poses.h"
#include "gts/synth/generator.h"

namespace gts {
namespace {

using namespace synth;
using Clock = std::chrono::steady_clock;

constexpr int kViews = 4;

struct Setup {
  std::vector<View> views;                     // of scene 1, with their ground truth
  std::vector<int> sceneObjects;               // object ids standing in it (training objects only)
  std::vector<detect::TrainedObject> objects;  // scene objects first, then the others
  int imposters = 0;
};

const Setup& setup() {
  static const Setup s = [] {
    Setup s;
    SynthContext ctx{SynthOptions{}};
    const SceneLayout layout = layoutScene(ctx.options(), ctx.catalogue(), 0);
    const std::vector<RenderItem> items = ctx.sceneItems(layout);
    for (int v = 0; v < kViews && v < int(layout.cameraToScene.size()); ++v)
      s.views.push_back(ctx.testView(layout, items, v));
    std::set<int> inScene;
    for (const Placement& p : layout.placements) {
      const ObjectSpec& o = ctx.catalogue()[std::size_t(p.object)];
      if (o.imposter)
        ++s.imposters;
      else
        inScene.insert(p.object);
    }
    std::vector<int> order(inScene.begin(), inScene.end());
    for (int o = 0; o < int(ctx.catalogue().size()); ++o)
      if (!ctx.catalogue()[std::size_t(o)].imposter && !inScene.count(o)) order.push_back(o);
    for (int o : inScene)
      s.sceneObjects.push_back(ctx.catalogue()[std::size_t(o)].id);
    s.objects.resize(order.size());
    parallelFor(0, order.size(), [&](std::size_t i) {
      const int o = order[i];
      const ObjectSpec& spec = ctx.catalogue()[std::size_t(o)];
      detect::ObjectTrainer trainer(spec.id, spec.name, {});
      const auto poses = objectTrainingPoses(spec, ctx.options().trainingViews);
      for (std::size_t v = 0; v < poses.size(); ++v)
        trainer.add(ctx.trainingView(o, int(v), poses[v]));
      s.objects[i] = trainer.finish();
    });
    return s;
  }();
  return s;
}

// Records the longest time between two cancellation checks (how long a Cancel would wait).
class Watch : public ProgressSink {
 public:
  void report(double, const std::string&) override {}
  bool cancelled() const override {
    const auto now = Clock::now();
    std::lock_guard<std::mutex> lock(mutex_);
    auto& last = last_[std::this_thread::get_id()];
    if (last != Clock::time_point{})
      longest_ = std::max(longest_, std::chrono::duration<double>(now - last).count());
    last = now;
    return false;
  }
  void start() const {
    std::lock_guard<std::mutex> lock(mutex_);
    last_[std::this_thread::get_id()] = Clock::now();
  }
  double longest() const { return longest_; }

 private:
  mutable std::mutex mutex_;
  mutable std::map<std::thread::id, Clock::time_point> last_;
  mutable double longest_ = 0;
};

std::map<int, double>& secondsPerView() {
  static std::map<int, double> m;
  return m;
}

void BM_DetectPerView(benchmark::State& state) {
  const Setup& s = setup();
  const int n = int(state.range(0));
  if (!bench::check(state, int(s.objects.size()) >= n, "fewer trained objects than asked")) return;
  detect::ModelSet models;
  models.objects.assign(s.objects.begin(), s.objects.begin() + n);
  const auto built = Clock::now();
  const detect::Detector detector(models);
  state.counters["detector_setup_s"] = std::chrono::duration<double>(Clock::now() - built).count();

  std::vector<detect::ViewDetections> out(s.views.size());
  Watch watch;
  double wall = 0;
  for (auto _ : state) {
    const auto t = Clock::now();
    parallelFor(0, s.views.size(), [&](std::size_t i) {
      const View& v = s.views[i];
      const Eigen::Vector3d gravity =
          v.cameraToScene->linear().transpose() * Eigen::Vector3d(0, 0, -1);
      watch.start();
      out[i] = detector.detect({v.color, v.cloud, v.intrinsics, gravity}, &watch);
      watch.cancelled();
    });
    wall += std::chrono::duration<double>(Clock::now() - t).count();
  }
  const double perView = wall / double(state.iterations()) / double(s.views.size());
  secondsPerView()[n] = perView;
  detect::StageTimes sum;
  for (const detect::ViewDetections& d : out) {
    sum.segmentation += d.times.segmentation;
    sum.features += d.times.features;
    sum.pose += d.times.pose;
    sum.verification += d.times.verification;
    sum.restingFits += d.times.restingFits;
    sum.total += d.times.total;
  }
  const double views = double(out.size());
  state.counters["objects"] = n;
  state.counters["s_per_view"] = perView;
  state.counters["segmentation_s"] = sum.segmentation / views;
  state.counters["features_s"] = sum.features / views;
  state.counters["pose_s"] = sum.pose / views;
  state.counters["resting_fits_s"] = sum.restingFits / views;  // part of pose_s
  state.counters["verification_s"] = sum.verification / views;
  state.counters["one_view_s"] = sum.total / views;  // one view alone, start to end
  state.counters["longest_uncancellable_s"] = watch.longest();

  // The detector's output on its own input: the scene's objects are among the models.
  const std::set<int> known(s.sceneObjects.begin(), s.sceneObjects.end());
  int visible = 0, found = 0, wrong = 0;
  for (std::size_t i = 0; i < out.size(); ++i) {
    const auto hyps = detect::toHypotheses(out[i], 1, int(i));
    std::vector<bool> matched(s.views[i].instances.size(), false);
    for (const Hypothesis& h : hyps) {
      if (!h.declared) continue;
      bool ok = false;
      for (std::size_t g = 0; g < s.views[i].instances.size(); ++g) {
        const GtInstance& gt = s.views[i].instances[g];
        if (!matched[g] && gt.objectId == h.objectId &&
            (gt.pose.translation() - h.pose.translation()).norm() < 0.03)
          matched[g] = ok = true;
      }
      wrong += !ok;
    }
    for (std::size_t g = 0; g < s.views[i].instances.size(); ++g) {
      const GtInstance& gt = s.views[i].instances[g];
      if (gt.visibleFraction.value_or(0) >= 0.5 && known.count(gt.objectId)) {
        ++visible;
        found += matched[g];
      }
    }
  }
  state.counters["mostly_visible"] = visible;
  state.counters["found"] = found;
  state.counters["wrong"] = wrong;
  bench::check(state, visible > 0, "the scene has no mostly visible object");
  bench::check(state, 2 * found >= visible,
               "found " + std::to_string(found) + " of " + std::to_string(visible) +
                   " mostly visible objects");
  // With 10 models some of the scene's objects are not among them and act as imposters.
  bench::check(state, 4 * wrong <= found + wrong,
               std::to_string(wrong) + " of " + std::to_string(found + wrong) +
                   " declared detections wrong (more than a quarter)");
  bench::check(state, watch.longest() < 0.2,
               "a Cancel would wait " + std::to_string(watch.longest()) + " s");
  bench::check(state, perView <= 2.0, "more than 2 s per view");
  if (n == 35 && secondsPerView().count(10))
    bench::check(state, perView <= 2 * secondsPerView()[10],
                 "35 objects take more than twice the time of 10");
}
BENCHMARK(BM_DetectPerView)
    ->Arg(10)
    ->Arg(20)
    ->Arg(35)
    ->Unit(benchmark::kSecond)
    ->Iterations(2)
    ->UseRealTime();

}  // namespace
}  // namespace gts

GTS_BENCHMARK_MAIN();
