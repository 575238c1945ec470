// gtstudio-cli merge: the shards of a batch run (`--shard K/N`) joined into what one run over all
// of their scenes writes. Every shard must be there once, all of the same run; nothing is written
// otherwise.
#include <filesystem>
#include <iostream>

#include "commands.h"
#include "gts/common/error.h"
#include "gts/detect/breakdown.h"

namespace fs = std::filesystem;

namespace gts::cli {

void addMergeCommand(CLI::App& app, int& exitCode) {
  struct Args {
    std::string kind, out;
    std::vector<std::string> shards;
    bool force = false;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "merge", "Join the shards of a batch run (--shard K/N) into the whole run's output");
  cmd->add_option("kind", args->kind, "What the shards are: detect (results CSV + breakdown)")
      ->required()
      ->check(CLI::IsMember({"detect"}));
  cmd->add_option("shards", args->shards, "The shards' outputs (detect: their RESULTS.csv)")
      ->required();
  cmd->add_option("--out,-o", args->out, "The merged output (detect: RESULTS.csv, .json beside)")
      ->required();
  cmd->add_flag("--force", args->force,
                "Replace an existing output once the merged one is complete");
  cmd->callback([args, &exitCode]() {
    const fs::path csv = args->out;
    const fs::path json = detect::breakdownFileOf(csv);
    for (const fs::path& f : {csv, json})
      if (fs::exists(f) && !args->force) throw Error(f, "exists; pass --force to replace it");
    std::vector<std::pair<fs::path, detect::DetectionRun>> shards;
    for (const std::string& s : args->shards) {
      const fs::path file = detect::breakdownFileOf(s);
      if (!fs::exists(file))
        throw Error(file, "does not exist: merge needs the breakdown detect writes beside " + s);
      shards.emplace_back(s, detect::readDetectionBreakdown(file));
    }
    const detect::DetectionRun merged = detect::mergeDetectionShards(shards);
    detect::writeDetectionRun(csv, merged);
    std::cout << "merged " << shards.size() << " shards (" << merged.views.size()
              << " views)\nwrote " << csv.string() << " and " << json.string() << "\n";
    exitCode = kOk;
  });
}

}  // namespace gts::cli
