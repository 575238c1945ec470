// The dataset loop: presets, training objects, test scenes, progress, cancellation and the
// writer. View rendering runs on worker threads; writing stays on the calling thread and in
// order, so the output is the same whatever the thread timing.
#include "gts/synth/synthesize.h"

#include <deque>
#include <future>
#include <thread>

#include "gts/common/error.h"
#include "gts/io/staged_folder.h"
#include "gts/synth/generator.h"

namespace gts {

SynthOptions SynthOptions::small() {
  SynthOptions o;
  o.objects = 6;
  o.imposters = 2;
  o.scenes = 3;
  o.viewsPerScene = 4;
  o.minObjectsPerScene = 4;
  o.maxObjectsPerScene = 6;
  // One ring of 12 views and the top: enough for a model cloud, fast enough for tests.
  o.trainingViews = 13;
  o.trainWidth = 320;
  o.trainHeight = 240;
  return o;
}

SynthOptions SynthOptions::preset(const std::string& name) {
  if (name == "default") return SynthOptions{};
  if (name == "small") return small();
  if (name == "demo") {
    SynthOptions o;
    o.objects = 8;
    o.imposters = 2;
    o.scenes = 4;
    o.viewsPerScene = 6;
    o.minObjectsPerScene = 4;
    o.maxObjectsPerScene = 8;
    o.trainingViews = 12;
    return o;
  }
  throw Error("unknown synth preset \"" + name + "\" (expected default, small or demo)");
}

namespace synth {

namespace {

void validate(const SynthOptions& o) {
  auto require = [](bool ok, const std::string& what) {
    if (!ok) throw Error("synth options: " + what);
  };
  require(o.objects >= 1 && o.objects <= 99, "objects must be in 1..99 (TUW names are object_NN)");
  require(o.imposters >= 0, "imposters must not be negative");
  require(o.scenes >= 0 && o.scenes <= 99, "scenes must be in 0..99 (TUW names are T_NN)");
  require(o.viewsPerScene >= 1, "viewsPerScene must be at least 1");
  require(o.minObjectsPerScene >= 1 && o.maxObjectsPerScene >= o.minObjectsPerScene,
          "need 1 <= minObjectsPerScene <= maxObjectsPerScene");
  require(o.trainingViews >= 1, "trainingViews must be at least 1");
  require(o.trainWidth >= 16 && o.trainHeight >= 16 && o.testWidth >= 16 && o.testHeight >= 16,
          "image sizes must be at least 16 x 16");
}

// Runs produce(i) for i in [0, n) on up to `threads` workers ahead of the consumer and hands
// the results to consume(i, result) on this thread, strictly in order.
template <class T, class Produce, class Consume>
void orderedParallel(int n, int threads, Produce produce, Consume consume) {
  std::deque<std::future<T>> pending;
  int next = 0;
  auto launch = [&]() { pending.push_back(std::async(std::launch::async, produce, next++)); };
  while (next < n && static_cast<int>(pending.size()) < threads)
    launch();
  for (int i = 0; i < n; ++i) {
    T value = pending.front().get();
    pending.pop_front();
    if (next < n) launch();
    consume(i, std::move(value));
  }
}

}  // namespace

SynthSummary synthesizeDataset(const SynthOptions& options, const std::filesystem::path& out,
                               ProgressSink& progress, const ViewObserver& observer) {
  validate(options);
  progress.report(0.0, "making objects and textures");
  SynthContext ctx(options);
  const int threads = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  std::vector<SceneLayout> layouts;
  for (int s = 0; s < options.scenes; ++s)
    layouts.push_back(layoutScene(options, ctx.catalogue(), s));
  progress.throwIfCancelled();

  // Progress in units of one 640 x 480 render.
  const double trainUnit = double(options.trainWidth) * options.trainHeight / (640.0 * 480.0);
  const double testUnit = 1.5 * double(options.testWidth) * options.testHeight / (640.0 * 480.0);
  double total = 0.05 * (options.objects + options.imposters) +
                 options.objects * options.trainingViews * trainUnit;
  for (const auto& l : layouts)
    total += testUnit * static_cast<double>(l.cameraToScene.size());
  double done = 0.05 * (options.objects + options.imposters);
  auto report = [&](double units, const std::string& stage) {
    done += units;
    progress.report(std::min(1.0, done / total), stage);
  };

  // Built beside `out` and renamed into place when complete: a killed run leaves no dataset
  // under the final name, and --force keeps the old one until the new one is there.
  StagedFolder staged(out, options.force, "synth");
  auto writer = makeDatasetWriter(options.format, staged.path());
  writer->setGravity(Eigen::Vector3d(0, 0, -1));
  SynthSummary summary;

  for (int i = 0; i < options.objects; ++i) {
    const ObjectSpec& spec = ctx.catalogue()[i];
    ObjectModel model;
    model.id = spec.id;
    model.name = spec.name;
    model.diameter = spec.mesh->diameter();
    const auto poses = objectTrainingPoses(spec, options.trainingViews);
    ModelCloudBuilder cloud;
    const std::string stage = "object " + std::to_string(i + 1) + "/" +
                              std::to_string(options.objects) + " (" + spec.name + ")";
    orderedParallel<TrainingViewData>(
        static_cast<int>(poses.size()), threads,
        [&](int v) { return ctx.trainingView(i, v, poses[v]); },
        [&](int v, TrainingViewData&& view) {
          progress.throwIfCancelled();
          cloud.add(view);
          writer->writeTrainingView(model, v, view);
          report(trainUnit, stage + ": training view " + std::to_string(v + 1) + "/" +
                                std::to_string(poses.size()));
        });
    cv::Mat xyz, color;
    cloud.build(0.003, xyz, color);
    writer->writeModel(model, *spec.mesh, xyz, color);
    ++summary.objects;
  }

  for (const SceneLayout& layout : layouts) {
    // Recorded so that `score` can tell detections on them from other false positives.
    for (const Placement& p : layout.placements) {
      const ObjectSpec& spec = ctx.catalogue()[std::size_t(p.object)];
      if (spec.imposter)
        writer->addImposter({layout.sceneId, spec.name, p.modelToScene, spec.bounds()});
    }
    const std::vector<RenderItem> items = ctx.sceneItems(layout);
    SceneInfo info;
    info.id = layout.sceneId;
    info.name = layout.name;
    const int nViews = static_cast<int>(layout.cameraToScene.size());
    const std::string stage =
        "scene " + std::to_string(layout.sceneId) + "/" + std::to_string(options.scenes);
    orderedParallel<View>(
        nViews, threads, [&](int v) { return ctx.testView(layout, items, v); },
        [&](int v, View&& view) {
          progress.throwIfCancelled();
          if (observer) observer(info, view);
          writer->writeView(info, view);
          ++summary.views;
          summary.instances += static_cast<int>(view.instances.size());
          for (const auto& g : view.instances)
            if (g.visibleFraction.value_or(0.0) < 0.01) ++summary.fullyOccluded;
          report(testUnit,
                 stage + ": view " + std::to_string(v + 1) + "/" + std::to_string(nViews));
        });
    ++summary.scenes;
  }
  progress.throwIfCancelled();
  writer->finish();
  progress.throwIfCancelled();
  staged.commit();
  summary.notes = staged.notes();
  progress.report(1.0, "done");
  return summary;
}

}  // namespace synth

SynthSummary synthesizeDataset(const SynthOptions& options, const std::filesystem::path& out,
                               ProgressSink& progress) {
  return synth::synthesizeDataset(options, out, progress, {});
}

}  // namespace gts
