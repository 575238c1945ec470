// gtstudio-cli convert: rewrite a dataset in another layout.
#include <iostream>

#include "commands.h"
#include "gts/io/convert.h"
#include "gts/io/open_dataset.h"
#include "stderr_progress.h"

namespace gts::cli {

void addConvertCommand(CLI::App& app, int& exitCode) {
  struct Args {
    std::string dataset, to, out;
    bool force = false, quiet = false;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "convert",
      "Write a dataset (models, training views, test views, ground truth) in another "
      "layout");
  cmd->add_option("DATASET", args->dataset, "Source dataset folder")->required();
  cmd->add_option("--to", args->to, "Target layout")
      ->required()
      ->check(CLI::IsMember({"bop", "willow", "tuw"}));
  cmd->add_option("--out,-o", args->out, "Output folder (must be new or empty)")->required();
  cmd->add_flag("--force", args->force,
                "Replace a non-empty output folder once the new dataset is complete");
  cmd->add_flag("--quiet,-q", args->quiet, "No progress on stderr");
  cmd->callback([args, &exitCode]() {
    auto dataset = openDataset(args->dataset);
    StderrProgress progress(args->quiet);
    const DatasetFormat to = datasetFormatFromString(args->to);
    const std::vector<std::string> notes =
        convertDataset(*dataset, to, args->out, WriterOptions{args->force}, progress);
    progress.done();
    std::cout << "wrote " << args->out << " (" << toString(to) << ") from " << args->dataset << " ("
              << dataset->format() << ")\n";
    for (const std::string& n : notes)
      std::cout << "note: " << n << "\n";
    exitCode = kOk;
  });
}

}  // namespace gts::cli
