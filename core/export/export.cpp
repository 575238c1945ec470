// The export of corrected ground truth (layout and rules in gts/export/export.h): one pass over
// the views, each loaded once, corrected, and handed to every writer; then the label-set
// variants share willow/'s clouds and models, the change summary is written, and the finished
// folder is swapped in.
#include "gts/export/export.h"

#include <chrono>
#include <functional>
#include <memory>

#include "change_recorder.h"
#include "change_summary_json.h"
#include "corrected_view.h"
#include "export_facts.h"
#include "gts/annotate/project.h"
#include "gts/common/error.h"
#include "gts/common/numbers.h"
#include "gts/common/parallel.h"
#include "gts/io/atomic_file.h"
#include "gts/io/bop_format.h"
#include "gts/io/convert.h"
#include "gts/io/shard_folder.h"
#include "gts/io/staged_folder.h"
#include "gts/io/willow_format.h"
#include "link_tree.h"

namespace fs = std::filesystem;

namespace gts {
namespace {

using Clock = std::chrono::steady_clock;

// Hands every part to each of several writers, so a model or view is read once for all formats.
// The writers are independent (own folders, own state), so the first writes on this thread and
// the others on their own: the TUW clouds' compression and BOP's PNG encoding overlap.
class FanOutWriter : public DatasetWriter {
 public:
  void add(DatasetWriter* w) {
    if (w) writers_.push_back(w);
  }
  void writeModel(const ObjectModel& model, const Mesh& mesh, const cv::Mat& xyz,
                  const cv::Mat& color) override {
    each([&](DatasetWriter& w) { w.writeModel(model, mesh, xyz, color); });
  }
  void writeTrainingView(const ObjectModel& model, int index,
                         const TrainingViewData& view) override {
    each([&](DatasetWriter& w) { w.writeTrainingView(model, index, view); });
  }
  void writeView(const SceneInfo& scene, const View& view) override {
    each([&](DatasetWriter& w) { w.writeView(scene, view); });
  }
  void setGravity(const Eigen::Vector3d& g) override {
    for (DatasetWriter* w : writers_)
      w->setGravity(g);
  }
  void addImposter(const ImposterPlacement& imposter) override {
    for (DatasetWriter* w : writers_)
      w->addImposter(imposter);
  }
  void finish() override {
    each([](DatasetWriter& w) { w.finish(); });
  }

 private:
  // Runs `f` on every writer at once (on the core's parallel loop) and rethrows the first
  // failure once the others have stopped.
  void each(const std::function<void(DatasetWriter&)>& f) {
    parallelFor(0, writers_.size(), [&](std::size_t i) { f(*writers_[i]); });
  }

  std::vector<DatasetWriter*> writers_;
};

// A view carrying only ground truth, for the writers of the label-set variants.
View groundTruthOnly(const View& v) {
  View out;
  out.sceneId = v.sceneId;
  out.viewId = v.viewId;
  out.intrinsics = v.intrinsics;
  out.cameraToScene = v.cameraToScene;
  return out;
}

}  // namespace

bool inExportedLabelSet(const GtInstance& instance, LabelSet set, double twentyThreshold) {
  MatchOptions o;
  o.minVisibleFraction = twentyThreshold;
  const GtRole role = gtRole(instance, set, o);
  switch (set) {
    case LabelSet::Original:
      return true;  // Ignore instances are don't-care there, but still ground truth
    case LabelSet::Vis:
      return role != GtRole::Absent;
    case LabelSet::Twenty:
      return role == GtRole::Counted;
  }
  return true;
}

ExportReport exportCorrected(const AnnotationDocument& doc, const fs::path& out,
                             const ExportOptions& options, ProgressSink& progress) {
  const Clock::time_point start = Clock::now();
  if (!options.willow && !options.bop)
    throw Error(out, "nothing to export: choose the willow or the bop format, or both");
  options.visibility.policy.validate();
  if (!(options.visibility.delta > 0)) throw Error("export: the visibility delta must be positive");
  const Dataset& dataset = doc.dataset();
  refuseOverlap(dataset.root(), out);
  progress.report(0.0, "export: loading meshes");
  StagedFolder folder(out, options.force, "export");
  ExportReport report;
  report.cleanup = folder.notes();
  const fs::path& root = folder.path();

  const detail::ViewCorrector corrector(doc, options, report.notes);
  std::unique_ptr<DatasetWriter> willow, vis, twenty, bop;
  FanOutWriter full, variants;
  if (options.willow) {
    WriterOptions gtOnly;
    gtOnly.groundTruthOnly = true;
    willow = makeWillowWriter(root / ExportLayout::kWillow);
    vis = makeWillowWriter(root / ExportLayout::kWillowVis, gtOnly);
    twenty = makeWillowWriter(root / ExportLayout::kWillow20, gtOnly);
    full.add(willow.get());
    variants.add(vis.get());
    variants.add(twenty.get());
  }
  if (options.bop) {
    bop = makeBopWriter(root / ExportLayout::kBop);
    full.add(bop.get());
  }

  // A shard exports every N-th scene from the K-th (and every model, alike in every shard).
  const auto& scenes = dataset.scenes();
  std::vector<int> runScenes, shardScenes;
  std::size_t views = 0;
  for (std::size_t s = 0; s < scenes.size(); ++s) {
    runScenes.push_back(scenes[s].id);
    if (inShard(s, options.shard)) {
      shardScenes.push_back(scenes[s].id);
      views += scenes[s].views.size();
    }
  }
  // + the index files and links, + the change summary
  const std::size_t steps = modelPartCount(dataset) + views + 2;
  std::size_t done = 0;
  auto step = [&](const std::string& stage) {
    progress.throwIfCancelled();
    progress.report(double(done++) / double(steps), "export: " + stage);
  };
  writeModels(dataset, full, step);

  detail::ChangeRecorder recorder(doc);
  const double twentyAt = options.visibility.policy.twentyThreshold;
  for (std::size_t s = 0; s < scenes.size(); ++s) {
    if (!inShard(s, options.shard)) continue;
    for (std::size_t v = 0; v < scenes[s].views.size(); ++v) {
      step("view " + std::to_string(v + 1) + "/" + std::to_string(scenes[s].views.size()) +
           " of scene " + scenes[s].name);
      const detail::CorrectedView corrected = corrector.correct(s, v);
      full.writeView(scenes[s], corrected.view);
      View visView = groundTruthOnly(corrected.view), twentyView = visView;
      std::vector<detail::ExportedInstance> exported;
      for (std::size_t i = 0; i < corrected.view.instances.size(); ++i) {
        const GtInstance& g = corrected.view.instances[i];
        detail::ExportedInstance e{
            corrected.keys[i], g, inExportedLabelSet(g, LabelSet::Vis, twentyAt),
            inExportedLabelSet(g, LabelSet::Twenty, twentyAt),
            i < corrected.contradictions.size() ? corrected.contradictions[i] : std::string()};
        if (e.inVis) visView.instances.push_back(g);
        if (e.inTwenty) twentyView.instances.push_back(g);
        exported.push_back(std::move(e));
      }
      if (vis) vis->writeView(scenes[s], visView);
      if (twenty) twenty->writeView(scenes[s], twentyView);
      recorder.recordView(s, v, exported);
      ++report.views;
      report.computedInstances += corrected.computed;
      report.keptInstances += int(corrected.view.instances.size()) - corrected.computed;
    }
  }

  step("writing index files");
  if (dataset.gravity) {
    full.setGravity(*dataset.gravity);
    variants.setGravity(*dataset.gravity);
  }
  for (const ImposterPlacement& imposter : dataset.imposters) {
    full.addImposter(imposter);
    variants.addImposter(imposter);
  }
  full.finish();
  variants.finish();
  if (options.willow) {
    for (const char* part : {"models", "test_set"}) {
      const fs::path shared = root / ExportLayout::kWillow / part;
      if (!fs::exists(shared)) continue;
      for (const char* variant : {ExportLayout::kWillowVis, ExportLayout::kWillow20}) {
        const detail::LinkCounts n = detail::linkTree(shared, root / variant / part);
        report.linkedFiles += n.linked;
        report.copiedFiles += n.copied;
      }
    }
  }

  step("writing the change summary");
  report.summary = recorder.summary();
  const detail::ExportFacts facts = detail::exportFacts(doc, options, report);
  writeTextAtomically(root / ExportLayout::kChangesMd,
                      report.summary.toMarkdown(detail::preambleLines(facts)));
  writeTextAtomically(root / ExportLayout::kChangesCsv, report.summary.toCsv());
  if (!options.shard.whole()) {
    ShardManifest m;
    m.kind = "export";
    m.record = {{}, options.shard, runScenes, shardScenes, {}};
    // What every shard of one export shares: its source, corrections and settings (the text of
    // changes.md says them all) and its formats.
    m.record.sameInEveryShard = {
        {"sources", facts.source + ", " + std::to_string(dataset.viewCount()) + " views"},
        {"corrections", correctionsFingerprint(doc.corrections())},
        {"settings",
         facts.visibility + (options.willow ? " willow" : "") + (options.bop ? " bop" : "")}};
    m.summary = nlohmann::json{{"facts", detail::exportFactsJson(facts)},
                               {"changes", detail::changeSummaryJson(report.summary)}}
                    .dump();
    writeShardManifest(root, m);
  }

  // The last point at which a cancel leaves nothing behind.
  progress.throwIfCancelled();
  folder.commit();
  if (options.willow)
    for (const char* name :
         {ExportLayout::kWillow, ExportLayout::kWillowVis, ExportLayout::kWillow20})
      report.written.push_back(folder.out() / name);
  if (options.bop) report.written.push_back(folder.out() / ExportLayout::kBop);
  report.written.push_back(folder.out() / ExportLayout::kChangesMd);
  report.written.push_back(folder.out() / ExportLayout::kChangesCsv);
  report.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  progress.report(1.0, "export: done");
  return report;
}

}  // namespace gts
