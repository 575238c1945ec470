// gtstudio-cli train: the detector's object models from a dataset's training views.
#include <chrono>
#include <iostream>

#include "commands.h"
#include "gts/common/error.h"
#include "gts/common/numbers.h"
#include "gts/dataset/dataset.h"
#include "gts/detect/training.h"
#include "gts/io/open_dataset.h"
#include "stderr_progress.h"

namespace fs = std::filesystem;

namespace gts::cli {

void addTrainCommand(CLI::App& app, int& exitCode) {
  struct Args {
    std::string dataset, out;
    int threads = 0;
    bool force = false, quiet = false;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "train", "Train the detector's models (SIFT, colour, shape, model cloud) per object");
  cmd->add_option("dataset", args->dataset, "Dataset folder")->required();
  cmd->add_option("--out,-o", args->out, "Models folder to write (never inside the dataset)")
      ->required();
  cmd->add_option("--threads", args->threads, "Objects trained at once (0 = all cores)")
      ->check(CLI::Range(0, 256));
  cmd->add_flag("--force", args->force,
                "Replace a non-empty models folder once the new models are complete");
  cmd->add_flag("--quiet,-q", args->quiet, "No progress on stderr");
  cmd->callback([args, &exitCode]() {
    detect::requireOutsideDataset(args->out, args->dataset);
    StderrProgress progress(args->quiet);
    const auto dataset = openDataset(args->dataset);
    const auto start = std::chrono::steady_clock::now();
    detect::TrainingRun run = detect::trainModels(*dataset, {}, progress, args->threads);
    detect::writeModelSet(run.models, args->out, args->force);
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
              << "wrote " << args->out << "\n";
    for (const std::string& note : run.rendered)
      std::cout << "note: " << note << "\n";
    for (const std::string& note : run.notes)
      std::cout << "note: " << note << "\n";
    exitCode = run.notes.empty() ? kOk : kIncomplete;
  });
}

}  // namespace gts::cli
