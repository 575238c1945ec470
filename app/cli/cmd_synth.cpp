// gtstudio-cli synth: generate a Willow-like dataset with exact ground-truth visibility.
#include <iostream>

#include "commands.h"
#include "gts/common/numbers.h"
#include "gts/synth/synthesize.h"
#include "stderr_progress.h"

namespace gts::cli {

namespace {
// Parses "640x480".
bool parseResolution(const std::string& text, int& w, int& h) {
  const auto x = text.find('x');
  if (x == std::string::npos) return false;
  const std::optional<int> pw = parseInt(text.substr(0, x)), ph = parseInt(text.substr(x + 1));
  if (!pw || !ph) return false;
  w = *pw;
  h = *ph;
  return w >= 16 && h >= 16 && w <= 8192 && h <= 8192;
}
}  // namespace

void addSynthCommand(CLI::App& app, int& exitCode) {
  struct Args {
    std::string out, preset = "default", format = "willow", textures, trainRes, sensor = "kinect",
                     shard;
    std::uint64_t seed = 1;
    int objects = -1, scenes = -1, views = -1;
    bool force = false, quiet = false;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "synth",
      "Generate a deterministic Willow-like dataset (objects, training views, test "
      "scenes with exact visibility)");
  cmd->add_option("--out,-o", args->out, "Output folder (must be new or empty)")->required();
  cmd->add_option("--preset", args->preset,
                  "default (35 objects, 24 scenes x 20 views), demo, small")
      ->check(CLI::IsMember({"default", "demo", "small"}));
  cmd->add_option("--format", args->format, "Output layout")
      ->check(CLI::IsMember({"willow", "tuw", "bop"}));
  cmd->add_option("--seed", args->seed, "Random seed (same seed, same dataset)");
  cmd->add_option("--objects", args->objects, "Number of training objects")
      ->check(CLI::Range(1, 200));
  cmd->add_option("--scenes", args->scenes, "Number of test scenes")->check(CLI::Range(1, 500));
  cmd->add_option("--views", args->views, "Views per scene (at most)")->check(CLI::Range(1, 200));
  cmd->add_option("--textures", args->textures, "Folder of photos to crop extra textures from")
      ->check(CLI::ExistingDirectory);
  cmd->add_option("--sensor", args->sensor,
                  "Depth sensor model: kinect (calibrated to a real Kinect) or clean (exact "
                  "geometry)")
      ->check(CLI::IsMember({"kinect", "clean"}));
  cmd->add_option("--train-resolution", args->trainRes, "Training view size, e.g. 1280x1024");
  cmd->add_flag("--force", args->force,
                "Replace a non-empty output folder once the new dataset is complete");
  cmd->add_option("--shard", args->shard,
                  "Generate only shard K of N: every N-th scene and object from the K-th, each as "
                  "the whole run makes it (merge synth joins the shards into the whole dataset)");
  cmd->add_flag("--quiet,-q", args->quiet, "No progress on stderr");
  cmd->callback([args, &exitCode]() {
    SynthOptions o = SynthOptions::preset(args->preset);
    if (!args->shard.empty()) o.shard = parseShard(args->shard);
    o.seed = args->seed;
    if (args->objects > 0) o.objects = args->objects;
    if (args->scenes > 0) o.scenes = args->scenes;
    if (args->views > 0) o.viewsPerScene = args->views;
    if (!args->textures.empty()) o.texturesDir = args->textures;
    o.sensor = args->sensor;
    if (!args->trainRes.empty() && !parseResolution(args->trainRes, o.trainWidth, o.trainHeight))
      throw CLI::ValidationError("--train-resolution", "expected WIDTHxHEIGHT, e.g. 1280x1024");
    o.format = datasetFormatFromString(args->format);
    o.force = args->force;
    StderrProgress progress(args->quiet);
    const SynthSummary s = synthesizeDataset(o, args->out, progress);
    progress.done();
    std::cout << "wrote " << args->out << " (" << toString(o.format) << "): " << s.objects
              << " objects, " << s.scenes << " scenes, " << s.views << " views, " << s.instances
              << " instances (" << s.fullyOccluded << " fully occluded)\n";
    if (!o.shard.whole())
      std::cout << "shard " << toString(o.shard) << " (merge synth joins the shards)\n";
    for (const std::string& n : s.notes)
      std::cout << "note: " << n << "\n";
    exitCode = kOk;
  });
}

}  // namespace gts::cli
