// The dataset loop: presets, training objects, test scenes, progress, cancellation and the
// writer. Views are rendered on the core's parallel loop; they are written one at a time and in
// order, so the output is the same whatever the thread timing.
#include "gts/synth/synthesize.h"

#include <mutex>
#include <optional>
#include <vector>

#include "gts/common/error.h"
#include "gts/common/parallel.h"
#include "gts/io/shard_folder.h"
#include "gts/io/staged_folder.h"
#include "gts/synth/generator.h"
#include "gts/synth/synth_shards.h"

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

namespace {
// The settings that make a dataset what it is (not force, not the shard), as text: shards of one
// run must agree on them.
std::string describeSettings(const SynthOptions& o) {
  auto n = [](auto v) { return std::to_string(v); };
  return "seed " + n(o.seed) + ", objects " + n(o.objects) + ", imposters " + n(o.imposters) +
         ", scenes " + n(o.scenes) + ", views " + n(o.viewsPerScene) + ", objects per scene " +
         n(o.minObjectsPerScene) + "-" + n(o.maxObjectsPerScene) + ", training views " +
         n(o.trainingViews) + " at " + n(o.trainWidth) + "x" + n(o.trainHeight) + ", test " +
         n(o.testWidth) + "x" + n(o.testHeight) + ", sensor " + o.sensor + ", textures '" +
         o.texturesDir.string() + "', format " + toString(o.format);
}
}  // namespace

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

// Runs produce(i) for i in [0, n) on the core's parallel loop and consume(i, result) strictly
// in order, one at a time (the writer takes one part at a time, and the output must not depend
// on the scheduling): whichever worker finishes a result hands over every result that is next
// in line, so writing overlaps with producing and nothing waits. n is a scene's views or an
// object's training views, so at most that many results are held at once.
template <class T, class Produce, class Consume>
void orderedParallel(int n, Produce produce, Consume consume) {
  std::vector<std::optional<T>> results(std::size_t(std::max(0, n)));
  std::mutex mutex;
  std::size_t next = 0;  // the first result not yet consumed
  parallelFor(0, results.size(), [&](std::size_t i) {
    T value = produce(int(i));
    std::lock_guard<std::mutex> lock(mutex);
    results[i] = std::move(value);
    for (; next < results.size() && results[next]; ++next) {
      consume(int(next), std::move(*results[next]));
      results[next].reset();
    }
  });
}

}  // namespace

SynthSummary synthesizeDataset(const SynthOptions& options, const std::filesystem::path& out,
                               ProgressSink& progress, const ViewObserver& observer) {
  validate(options);
  progress.report(0.0, "making objects and textures");
  SynthContext ctx(options);
  // A shard lays out only its scenes; each scene has its own random stream, so it is the same
  // scene as in the whole run.
  std::vector<SceneLayout> layouts;
  std::vector<int> runScenes;
  for (int s = 0; s < options.scenes; ++s) {
    runScenes.push_back(s + 1);  // layoutScene's scene ids
    if (inShard(std::size_t(s), options.shard))
      layouts.push_back(layoutScene(options, ctx.catalogue(), s));
  }
  std::vector<int> objects;
  for (int i = 0; i < options.objects; ++i)
    if (inShard(std::size_t(i), options.shard)) objects.push_back(i);
  progress.throwIfCancelled();

  // Progress in units of one 640 x 480 render.
  const double trainUnit = double(options.trainWidth) * options.trainHeight / (640.0 * 480.0);
  const double testUnit = 1.5 * double(options.testWidth) * options.testHeight / (640.0 * 480.0);
  double total = 0.05 * (options.objects + options.imposters) +
                 double(objects.size()) * options.trainingViews * trainUnit;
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

  for (int i : objects) {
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
        static_cast<int>(poses.size()), [&](int v) { return ctx.trainingView(i, v, poses[v]); },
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
        nViews, [&](int v) { return ctx.testView(layout, items, v); },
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
  if (!options.shard.whole()) {
    ShardManifest m;
    m.kind = "synth";
    m.record.shard = options.shard;
    m.record.runScenes = runScenes;
    for (const SceneLayout& l : layouts)
      m.record.shardScenes.push_back(l.sceneId);
    m.record.sameInEveryShard = {{"settings", describeSettings(options)}};
    m.summary = synthSummaryJson(summary);
    writeShardManifest(staged.path(), m);
  }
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
