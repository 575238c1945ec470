// gtstudio-cli merge: the shards of a batch run (`--shard K/N`) joined into what one run over all
// of their scenes writes. Every shard must be there once, all of the same run; nothing is written
// otherwise.
#include <filesystem>
#include <iostream>

#include "commands.h"
#include "gts/common/error.h"
#include "gts/detect/breakdown.h"
#include "gts/export/export_shards.h"
#include "gts/synth/synth_shards.h"
#include "stderr_progress.h"
#include "visibility_merge.h"

namespace fs = std::filesystem;

namespace gts::cli {

namespace {

void mergeDetect(const std::vector<std::string>& parts, const fs::path& csv) {
  const fs::path json = detect::breakdownFileOf(csv);
  std::vector<std::pair<fs::path, detect::DetectionRun>> shards;
  for (const std::string& s : parts) {
    const fs::path file = detect::breakdownFileOf(s);
    if (!fs::exists(file))
      throw Error(file, "does not exist: merge needs the breakdown detect writes beside " + s);
    shards.emplace_back(s, detect::readDetectionBreakdown(file));
  }
  const detect::DetectionRun merged = detect::mergeDetectionShards(shards);
  detect::writeDetectionRun(csv, merged);
  std::cout << "merged " << shards.size() << " shards (" << merged.views.size() << " views)\nwrote "
            << csv.string() << " and " << json.string() << "\n";
}

}  // namespace

void addMergeCommand(CLI::App& app, int& exitCode) {
  struct Args {
    std::string kind, out;
    std::vector<std::string> shards;
    bool force = false, quiet = false;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "merge", "Join the shards of a batch run (--shard K/N) into the whole run's output");
  cmd->add_option("kind", args->kind,
                  "What the shards are: detect (results CSV + breakdown), visibility (JSON "
                  "reports), export or synth (output folders)")
      ->required()
      ->check(CLI::IsMember({"detect", "visibility", "export", "synth"}));
  cmd->add_option("shards", args->shards,
                  "The shards' outputs: detect their RESULTS.csv, visibility their reports, "
                  "export and synth their folders")
      ->required();
  cmd->add_option("--out,-o", args->out,
                  "The merged output: detect RESULTS.csv (.json beside), visibility REPORT.csv "
                  "or .json, export and synth a new folder")
      ->required();
  cmd->add_flag("--force", args->force,
                "Replace an existing output once the merged one is complete");
  cmd->add_flag("--quiet,-q", args->quiet, "No progress on stderr");
  cmd->callback([args, &exitCode]() {
    const fs::path out = args->out;
    const std::vector<fs::path> shards(args->shards.begin(), args->shards.end());
    if (args->kind == "detect") {
      for (const fs::path& f : {out, detect::breakdownFileOf(out)})
        if (fs::exists(f) && !args->force) throw Error(f, "exists; pass --force to replace it");
      mergeDetect(args->shards, out);
    } else if (args->kind == "visibility") {
      if (out.extension() != ".csv" && out.extension() != ".json")
        throw Error(out, "a report must be a .csv or .json file");
      if (fs::exists(out) && !args->force) throw Error(out, "exists; pass --force to replace it");
      const int views = mergeVisibilityReports(shards, out);
      std::cout << "merged " << shards.size() << " shards (" << views << " views)\nwrote "
                << out.string() << "\n";
    } else if (args->kind == "export") {
      StderrProgress progress(args->quiet);
      const ExportMergeReport r = mergeExportShards(shards, out, args->force, progress);
      progress.done();
      for (const std::string& n : r.cleanup)
        std::cout << "note: " << n << "\n";
      std::cout << "merged " << shards.size() << " shards (" << r.views << " views, "
                << r.summary.changes.size() << " changes; " << r.linkedFiles
                << " files hard-linked from the shards, " << r.copiedFiles << " copied)\nwrote "
                << out.string() << "\n";
    } else {
      StderrProgress progress(args->quiet);
      const SynthSummary s = mergeSynthShards(shards, out, args->force, progress);
      progress.done();
      for (const std::string& n : s.notes)
        std::cout << "note: " << n << "\n";
      std::cout << "merged " << shards.size() << " shards: " << s.objects << " objects, "
                << s.scenes << " scenes, " << s.views << " views, " << s.instances << " instances ("
                << s.fullyOccluded << " fully occluded)\nwrote " << out.string() << "\n";
    }
    exitCode = kOk;
  });
}

}  // namespace gts::cli
