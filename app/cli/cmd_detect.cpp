// gtstudio-cli detect: the built-in detector on a dataset's test views, with trained models.
#include <chrono>
#include <iostream>
#include <optional>
#include <set>

#include "commands.h"
#include "gts/common/error.h"
#include "gts/common/numbers.h"
#include "gts/dataset/dataset.h"
#include "gts/dataset/shard.h"
#include "gts/detect/blend.h"
#include "gts/detect/breakdown.h"
#include "gts/detect/params.h"
#include "gts/detect/run.h"
#include "gts/io/open_dataset.h"
#include "stderr_progress.h"

namespace fs = std::filesystem;

namespace gts::cli {

void addDetectCommand(CLI::App& app, int& exitCode) {
  struct Args {
    std::string dataset, models, out, params, blending, verify, shard;
    std::optional<double> blendThreshold;
    std::vector<int> scenes;
    int threads = 0;
    bool force = false, quiet = false, physics = false;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "detect", "Run the built-in detector on the test views (BOP results CSV + JSON breakdown)");
  cmd->add_option("dataset", args->dataset, "Dataset folder")->required();
  cmd->add_option("--models,-m", args->models, "Models folder made by `train` on this dataset")
      ->required();
  cmd->add_option("--out,-o", args->out, "Results file RESULTS.csv (RESULTS.json beside it)")
      ->required();
  cmd->add_option("--scenes", args->scenes, "Only these scene ids");
  cmd->add_option("--shard", args->shard,
                  "K/N: only every N-th of the scenes, from the K-th (gtstudio-cli merge joins "
                  "the N shards' results into the whole run's)");
  cmd->add_option("--params", args->params,
                  "JSON file overriding detector parameters (the paper's values are the "
                  "defaults; unknown keys are an error)");
  cmd->add_option("--threads", args->threads, "Views detected at once (0 = all cores)")
      ->check(CLI::Range(0, 256));
  cmd->add_option("--blending", args->blending,
                  "none (the hand-set rules), blending, or blending+mf (needs train --blender)");
  cmd->add_option("--blend-threshold", args->blendThreshold,
                  "Blended score a detection needs (default: the parameters')");
  cmd->add_option("--verify", args->verify,
                  "none, or mcts: verify each view's hypotheses together by a tree search over "
                  "which subset best explains its depth (renders the dataset's meshes)");
  cmd->add_flag("--physics", args->physics,
                "With --verify mcts: settle each candidate solution on the table by a constrained "
                "physics simulation before scoring it; the settled poses are the output");
  cmd->add_flag("--force", args->force, "Replace existing results files");
  cmd->add_flag("--quiet,-q", args->quiet, "No progress on stderr");
  cmd->callback([args, &exitCode]() {
    const fs::path csv = args->out;
    const fs::path json = detect::breakdownFileOf(csv);
    for (const fs::path& f : {csv, json})
      if (fs::exists(f) && !args->force) throw Error(f, "exists; pass --force to replace it");
    detect::DetectorParams params =
        args->params.empty() ? detect::DetectorParams{} : detect::readDetectorParams(args->params);
    if (!args->blending.empty()) params.blending = detect::blendMethodFromString(args->blending);
    if (args->blendThreshold) params.rules.blendThreshold = *args->blendThreshold;
    if (!args->verify.empty()) params.verify.method = detect::verifyMethodFromString(args->verify);
    if (args->physics) params.verify.physics = true;
    if (params.verify.physics && params.verify.method == detect::VerifyMethod::None)
      throw Error("--physics needs the global verification: add --verify mcts");
    StderrProgress progress(args->quiet);
    const auto dataset = openDataset(args->dataset);
    const detect::ModelSet models = detect::readModelSet(args->models);
    detect::requireCurrent(models, *dataset, args->models);
    std::optional<detect::BlenderSet> blenders;
    if (params.blending != detect::BlendMethod::None)
      blenders = detect::readBlenderSet(detect::blenderFileOf(args->models));
    detect::Detector detector(models, params, blenders ? &*blenders : nullptr);
    if (params.verify.method != detect::VerifyMethod::None)
      detector.setMeshes([&](int id) -> std::shared_ptr<const Mesh> {
        try {
          return dataset->mesh(id);
        } catch (const Error& e) {
          std::cerr << "warning: " << e.what() << ": its detections are not verified\n";
          return nullptr;
        }
      });

    const Shard shard = args->shard.empty() ? Shard{} : parseShard(args->shard);
    std::vector<detect::ViewIndex> items;
    const std::set<int> wanted(args->scenes.begin(), args->scenes.end());
    detect::DetectionRun run;
    run.shard = shard;
    for (std::size_t s = 0; s < dataset->scenes().size(); ++s) {
      if (!wanted.empty() && !wanted.count(dataset->scenes()[s].id)) continue;
      const bool mine = inShard(run.runSceneIds.size(), shard);
      run.runSceneIds.push_back(dataset->scenes()[s].id);
      if (!mine) continue;
      run.shardSceneIds.push_back(dataset->scenes()[s].id);
      for (std::size_t v = 0; v < dataset->scenes()[s].views.size(); ++v)
        items.push_back({s, v});
    }
    run.models = args->models;
    run.dataset = args->dataset;
    run.paramsJson = detect::detectorParamsJson(detector.params());
    for (int m = 0; m < detect::kModalities; ++m)
      run.tolerances[std::size_t(m)] = detector.tolerances()[std::size_t(m)];
    const auto start = std::chrono::steady_clock::now();
    const detect::DetectViewsResult outcome = detect::detectViews(
        *dataset, detector, items, progress,
        [&run](const detect::ViewIndex&, int sceneId, int viewId, detect::ViewDetections&& d) {
          run.views[{sceneId, viewId}] =
              std::make_shared<const detect::ViewDetections>(std::move(d));
        },
        args->threads);
    progress.done();
    if (progress.cancelled()) {
      std::cerr << "cancelled; nothing written\n";
      exitCode = kFailed;
      return;
    }
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    detect::writeDetectionRun(csv, run);
    int declared = 0, rejected = 0;
    const HypothesisSet results = run.hypotheses();
    for (const auto& [key, hyps] : results.byView())
      for (const Hypothesis& h : hyps)
        ++(h.declared ? declared : rejected);
    const std::vector<std::string>& failures = outcome.failures;
    std::cout << "detected " << declared << " objects in " << outcome.done << " views (" << rejected
              << " best candidates rejected) in " << formatFixed(seconds, 1) << " s ("
              << formatFixed(items.empty() ? 0.0 : seconds / double(items.size()), 2)
              << " s per view)\nwrote " << csv.string() << " and " << json.string() << "\n";
    if (!shard.whole())
      std::cout << "shard " << toString(shard) << ": " << run.shardSceneIds.size() << " of "
                << run.runSceneIds.size() << " scenes (gtstudio-cli merge detect joins the "
                << shard.count << " shards)\n";
    for (const std::string& f : failures)
      std::cerr << "error: " << f << "\n";
    exitCode = failures.empty() ? kOk : kIncomplete;
  });
}

}  // namespace gts::cli
