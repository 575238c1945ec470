// gtstudio-cli diff: do two datasets hold the same ground truth?
#include <iostream>

#include "commands.h"
#include "gts/dataset/compare.h"
#include "gts/io/open_dataset.h"
#include "stderr_progress.h"

namespace gts::cli {

void addDiffCommand(CLI::App& app, int& exitCode) {
  struct Args {
    std::string a, b;
    CompareOptions options;
    bool ignoreLabels = false;
    int maxLines = 50;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "diff",
      "Compare the ground truth (instances, poses, labels, visible fractions) of two "
      "datasets; exit code 0 when equal within tolerance, 1 when they differ");
  cmd->add_option("A", args->a, "First dataset")->required();
  cmd->add_option("B", args->b, "Second dataset")->required();
  cmd->add_option("--translation-tol", args->options.translationTolerance, "metres");
  cmd->add_option("--rotation-tol", args->options.rotationTolerance, "radians");
  cmd->add_option("--fraction-tol", args->options.fractionTolerance, "visible fraction");
  cmd->add_flag("--ignore-labels", args->ignoreLabels, "Do not compare labels");
  cmd->add_option("--max-lines", args->maxLines, "Differences to print at most");
  cmd->callback([args, &exitCode]() {
    auto a = openDataset(args->a);
    auto b = openDataset(args->b);
    args->options.compareLabels = !args->ignoreLabels;
    StderrProgress progress;
    const CompareResult r = compareGroundTruth(*a, *b, args->options, progress);
    progress.done();
    int shown = 0;
    for (const auto& d : r.differences) {
      if (shown++ == args->maxLines) {
        std::cout << "... and " << r.differences.size() - args->maxLines << " more\n";
        break;
      }
      std::cout << d << "\n";
    }
    std::cout << (r.equal() ? "equal" : "different") << ": " << r.viewsCompared << " views, "
              << r.instancesCompared << " instances compared; max pose error "
              << r.maxTranslationError << " m, " << r.maxRotationError
              << " rad; max fraction error " << r.maxFractionError << "\n";
    exitCode = r.equal() ? kOk : kFailed;
  });
}

}  // namespace gts::cli
