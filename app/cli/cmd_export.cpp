// gtstudio-cli export: the corrected ground truth of a dataset (its own labels, or a project's
// corrections) as Willow / Willow-Vis / Willow-20 (TUW layout) and BOP, with a change summary.
// The same core function as the GUI's export (gts::exportCorrected); the dataset is only read.
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "commands.h"
#include "gts/annotate/project.h"
#include "gts/common/numbers.h"
#include "gts/dataset/shard.h"
#include "gts/export/export.h"
#include "gts/io/open_dataset.h"
#include "stderr_progress.h"

namespace gts::cli {

namespace {

namespace fs = std::filesystem;

fs::path canonicalOf(const fs::path& p) {
  return fs::weakly_canonical(fs::absolute(p)).lexically_normal();
}

bool isInside(const fs::path& inner, const fs::path& outer) {
  auto i = inner.begin();
  for (auto o = outer.begin(); o != outer.end() && !o->empty(); ++o, ++i)
    if (i == inner.end() || *i != *o) return false;
  return true;
}

void printSummary(const ExportReport& r, const std::string& from) {
  const ChangeCounts& t = r.summary.total;
  std::printf("exported:   %d views from %s in %s s\n", r.views, from.c_str(),
              formatFixed(r.seconds, 2).c_str());
  std::printf("label sets: original=%d vis=%d twenty=%d instances (source %d)\n", t.original, t.vis,
              t.twenty, t.sourceInstances);
  std::printf(
      "changes:    labels %d (manual %d, auto %d), poses edited %d, added %d, promoted %d, "
      "removed %d\n",
      t.labelsChanged(), t.labelsChanged(Provenance::Manual), t.labelsChanged(Provenance::Auto),
      t.posesEdited, t.added, t.promoted, t.removed);
  std::printf("visibility: %d instances recomputed, %d kept as they were\n", r.computedInstances,
              r.keptInstances);
  if (r.linkedFiles + r.copiedFiles > 0)
    std::printf("shared:     %zu files of willow/ hard-linked, %zu copied\n", r.linkedFiles,
                r.copiedFiles);
  for (const fs::path& p : r.written)
    std::printf("wrote:      %s\n", p.string().c_str());
  for (const std::string& n : r.notes)
    std::printf("note:       %s\n", n.c_str());
  for (const std::string& n : r.cleanup)
    std::printf("note:       %s\n", n.c_str());
}

}  // namespace

void addExportCommand(CLI::App& app, int& exitCode) {
  struct Args {
    std::string dataset, out, project, format = "all", rule = "occluder-aware", shard;
    double deltaMm = 15.0;
    bool force = false, noRecompute = false, quiet = false;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "export",
      "Export the corrected ground truth (a project's corrections, or the dataset's own labels) "
      "as willow/, willow-vis/ (fully occluded objects removed), willow-20/ (only objects at "
      "least 20 % visible) and bop/, with changes.md and changes.csv; visibility and auto labels "
      "are recomputed at the corrected poses. The dataset is not changed.");
  cmd->add_option("DATASET", args->dataset, "Source dataset folder")->required();
  cmd->add_option("--out,-o", args->out, "Output folder (must be new or empty)")->required();
  cmd->add_option("--project,-p", args->project,
                  "GT Studio project (.gtsproj) whose corrections to export");
  cmd->add_option("--format", args->format, "Which datasets to write")
      ->check(CLI::IsMember({"willow", "bop", "all"}))
      ->capture_default_str();
  cmd->add_flag("--force", args->force,
                "Replace a non-empty output folder once the export is done");
  cmd->add_flag("--no-recompute", args->noRecompute,
                "Keep the fractions and labels as they are (no rendering)");
  cmd->add_option("--rule", args->rule, "The fraction that drives the auto label")
      ->check(CLI::IsMember({"bop", "occluder-aware"}))
      ->capture_default_str();
  cmd->add_option("--delta", args->deltaMm, "Depth tolerance in mm (BOP: 15)")
      ->check(CLI::Range(0.1, 1000.0))
      ->capture_default_str();
  cmd->add_option("--shard", args->shard,
                  "Export only shard K of N: every N-th scene from the K-th, and every model "
                  "(merge export joins the shards' folders into the whole export)");
  cmd->add_flag("--quiet,-q", args->quiet, "No progress on stderr");
  cmd->callback([args, &exitCode]() {
    ExportOptions o;
    if (!args->shard.empty()) o.shard = parseShard(args->shard);
    o.willow = args->format != "bop";
    o.bop = args->format != "willow";
    o.force = args->force;
    o.recomputeVisibility = !args->noRecompute;
    o.visibility.rule = visibilityRuleFromString(args->rule);
    o.visibility.delta = args->deltaMm / 1000.0;

    std::optional<Project> project;
    if (!args->project.empty()) {
      project = readProject(args->project);
      if (canonicalOf(project->dataset) != canonicalOf(args->dataset))
        throw Error(args->project, "its dataset is " + project->dataset.string() + ", not " +
                                       args->dataset + "; export it with that dataset");
      // A forced export replaces the whole output folder; the project must not be in it.
      if (isInside(canonicalOf(args->project), canonicalOf(args->out)))
        throw Error(args->out, "contains the project " + args->project +
                                   "; choose an output folder that does not");
    }
    std::shared_ptr<const Dataset> dataset = openDataset(args->dataset);
    const AnnotationDocument doc =
        project ? AnnotationDocument::fromProject(dataset, *project) : AnnotationDocument(dataset);
    StderrProgress progress(args->quiet);
    const ExportReport report = exportCorrected(doc, args->out, o, progress);
    progress.done();
    printSummary(report, args->dataset + (project ? " with the corrections of " + args->project
                                                  : std::string(" (no project)")));
    if (!o.shard.whole())
      std::printf("shard:      %s (merge export joins the shards)\n", toString(o.shard).c_str());
    exitCode = kOk;
    if (o.recomputeVisibility && report.keptInstances > 0) {
      std::fprintf(stderr,
                   "gtstudio-cli: %d instance(s) kept as they were, their visibility not "
                   "recomputed (exit code 3):\n",
                   report.keptInstances);
      for (const std::string& n : report.notes)
        std::fprintf(stderr, "  %s\n", n.c_str());
      exitCode = kIncomplete;
    }
  });
}

}  // namespace gts::cli
