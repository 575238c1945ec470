// gtstudio-cli train: the detector's object models from a dataset's training views, and with
// --blender the ranking SVMs of blending, learnt from simulated occlusions of those models.
#include <chrono>
#include <iostream>

#include "commands.h"
#include "gts/common/error.h"
#include "gts/common/numbers.h"
#include "gts/dataset/dataset.h"
#include "gts/detect/blend.h"
#include "gts/detect/occlusions.h"
#include "gts/detect/training.h"
#include "gts/io/open_dataset.h"
#include "stderr_progress.h"

namespace fs = std::filesystem;

namespace gts::cli {

void addTrainCommand(CLI::App& app, int& exitCode) {
  struct Args {
    std::string dataset, out, models;
    int threads = 0;
    bool force = false, quiet = false, blender = false;
    detect::OcclusionParams occlusions;
    double c = detect::BlendTrainParams{}.C;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "train", "Train the detector's models (SIFT, colour, shape, model cloud) per object");
  cmd->add_option("dataset", args->dataset, "Dataset folder")->required();
  CLI::Option* out =
      cmd->add_option("--out,-o", args->out, "Models folder to write (never inside the dataset)");
  CLI::Option* models = cmd->add_option(
      "--models,-m", args->models,
      "Train only the blender, for the models already in this folder (with --blender)");
  out->excludes(models);
  cmd->add_flag("--blender", args->blender,
                "Also train blending's ranking SVMs on simulated occlusions (blender.json in the "
                "models folder)");
  cmd->add_option("--views-per-object", args->occlusions.viewsPerObject,
                  "Blender: views of each object occluded")
      ->check(CLI::Range(1, 1000));
  cmd->add_option("--occlusions-per-view", args->occlusions.occlusionsPerView,
                  "Blender: occlusions simulated per view")
      ->check(CLI::Range(1, 1000));
  cmd->add_option("--svm-c", args->c, "Blender: the ranking SVM's C (1 / lambda)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--threads", args->threads, "Objects trained at once (0 = all cores)")
      ->check(CLI::Range(0, 256));
  cmd->add_flag("--force", args->force,
                "Replace a non-empty models folder once the new models are complete");
  cmd->add_flag("--quiet,-q", args->quiet, "No progress on stderr");
  cmd->callback([args, &exitCode]() {
    if (args->out.empty() && args->models.empty())
      throw Error("train needs --out (models to write) or --models with --blender");
    if (!args->models.empty() && !args->blender)
      throw Error("--models trains only the blender: pass --blender too");
    const fs::path folder = args->out.empty() ? args->models : args->out;
    detect::requireOutsideDataset(folder, args->dataset);
    StderrProgress progress(args->quiet);
    const auto dataset = openDataset(args->dataset);
    if (args->models.empty() && !args->force && fs::exists(folder) && !fs::is_empty(folder))
      throw Error(folder,
                  "is not empty; pass --force to replace it once the new models are "
                  "complete");
    const fs::path blenderFile = detect::blenderFileOf(folder);
    if (!args->models.empty() && fs::exists(blenderFile) && !args->force)
      throw Error(blenderFile, "exists; pass --force to replace it");
    exitCode = kOk;
    detect::ModelSet trainedModels;
    if (args->models.empty()) {
      const auto start = std::chrono::steady_clock::now();
      detect::TrainingRun run = detect::trainModels(*dataset, {}, progress, args->threads);
      detect::writeModelSet(run.models, folder, args->force);
      progress.done();
      const double seconds =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      long features[detect::kModalities] = {};
      for (const detect::TrainedObject& o : run.models.objects)
        for (int m = 0; m < detect::kModalities; ++m)
          features[m] += o.features[m].size();
      const std::size_t n = run.models.objects.size();
      std::cout << "trained " << n << " objects from " << run.views << " views in "
                << formatFixed(seconds, 1) << " s ("
                << formatFixed(n > 0 ? seconds / double(n) : 0.0, 2) << " s per object)\n"
                << "features: sift " << features[0] << ", colour " << features[1] << ", shape "
                << features[2] << "\n"
                << "wrote " << folder.string() << "\n";
      for (const std::string& note : run.rendered)
        std::cout << "note: " << note << "\n";
      for (const std::string& note : run.notes)
        std::cout << "note: " << note << "\n";
      if (!run.notes.empty()) exitCode = kIncomplete;
      trainedModels = std::move(run.models);
    } else {
      trainedModels = detect::readModelSet(folder);
      detect::requireCurrent(trainedModels, *dataset, folder);
    }
    if (!args->blender) return;

    StderrProgress blendProgress(args->quiet);
    const auto start = std::chrono::steady_clock::now();
    const detect::Detector detector(trainedModels);
    const detect::OcclusionRun sim = detect::simulateOcclusions(
        *dataset, detector, args->occlusions, blendProgress, args->threads);
    detect::BlenderSet set;
    set.modelsHash = trainedModels.inputHash;
    set.occlusions = int(sim.samples.size());
    detect::BlendTrainParams svm;
    svm.C = args->c;
    const auto svmStart = std::chrono::steady_clock::now();
    set.scores =
        detect::trainBlender(detect::BlendMethod::Scores,
                             detect::blendExamples(detect::BlendMethod::Scores, sim.samples), svm);
    set.scoresAndMetafeatures = detect::trainBlender(
        detect::BlendMethod::ScoresAndMetafeatures,
        detect::blendExamples(detect::BlendMethod::ScoresAndMetafeatures, sim.samples), svm);
    const auto end = std::chrono::steady_clock::now();
    set.seconds = std::chrono::duration<double>(end - start).count();
    detect::writeBlenderSet(set, blenderFile);
    blendProgress.done();
    int withTruth = 0;
    for (const detect::OcclusionSample& s : sim.samples)
      withTruth += s.truth() >= 0;
    std::cout << "simulated " << sim.samples.size() << " occlusions in "
              << formatFixed(sim.seconds, 1) << " s; the true object is a candidate in "
              << withTruth << "\n";
    for (const detect::Blender* b : {&set.scores, &set.scoresAndMetafeatures})
      std::cout << "blender " << detect::toString(b->method) << ": " << b->examples << " examples, "
                << b->pairs << " ranking pairs, true object first in "
                << formatFixed(100 * b->trainingAccuracy, 1) << " % of them\n";
    std::cout << "ranking SVMs trained in "
              << formatFixed(std::chrono::duration<double>(end - svmStart).count(), 1)
              << " s; blender total " << formatFixed(set.seconds, 1) << " s\n"
              << "wrote " << blenderFile.string() << "\n";
    for (const std::string& note : sim.notes)
      std::cout << "note: " << note << "\n";
  });
}

}  // namespace gts::cli
