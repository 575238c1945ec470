// gtstudio-cli eval: the paper's evaluation of a built-in detection run - the three methods (the
// hand-set rules, blending, blending with metafeatures) on the three label sets, each method's
// thresholds chosen per scene by leave-one-out - from the run's breakdown, which keeps every
// candidate's scores, so nothing is detected again. Prints the table; --report writes it as
// Markdown, CSV and JSON; --json prints the JSON instead.
#include <iostream>
#include <optional>

#include "commands.h"
#include "ground_truth_source.h"
#include "gts/common/error.h"
#include "gts/detect/blend.h"
#include "gts/detect/breakdown.h"
#include "gts/detect/params.h"
#include "gts/eval/method_report.h"
#include "stderr_progress.h"

namespace fs = std::filesystem;

namespace gts::cli {

void addEvalCommand(CLI::App& app, int& exitCode) {
  struct Args {
    std::string source, results, report, models;
    std::vector<std::string> with;
    double translationTol = 0.03, minVisible = 0.2;
    bool json = false, force = false, quiet = false, noPoseErrors = false;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "eval",
      "The three methods (no blending, blending, blending+mf) on Willow / Willow-Vis / "
      "Willow-20 with leave-one-out thresholds, from a detection run");
  cmd->add_option("SOURCE", args->source,
                  "Dataset folder, or a project (*.gtsproj) to evaluate on its corrected labels")
      ->required();
  cmd->add_option("--results,-r", args->results,
                  "Results of gtstudio-cli detect (RESULTS.csv with RESULTS.json beside it)")
      ->required();
  cmd->add_option("--with", args->with,
                  "More runs of the same views, each evaluated as it was detected and added as "
                  "rows (e.g. one made with --verify mcts, one with --verify mcts --physics)");
  cmd->add_option("--models,-m", args->models,
                  "Models folder whose blender.json to use (default: the run's models)");
  cmd->add_option("--report", args->report,
                  "Write report.md, methods.csv, scenes.csv, failures.csv and "
                  "report.json into this folder");
  cmd->add_flag("--json", args->json, "Print the report as JSON instead of the table");
  cmd->add_flag("--force", args->force,
                "Replace a non-empty report folder once the new one is complete");
  cmd->add_option("--translation-tol", args->translationTol,
                  "Largest distance of the model centres for a match, metres (default 0.03)");
  cmd->add_option("--min-visible", args->minVisible,
                  "Willow-20: the visible fraction an instance needs to count (default 0.2)");
  cmd->add_flag("--no-pose-errors", args->noPoseErrors,
                "Skip the pose errors of the true positives (they render every model twice)");
  cmd->add_flag("--quiet,-q", args->quiet, "No progress on stderr");
  cmd->callback([args, &exitCode]() {
    const GroundTruthSource truth = openGroundTruth(args->source, "evaluating");
    const std::shared_ptr<const Dataset>& dataset = truth.dataset;
    const InstancesOf instancesOf = truth.instancesOf();
    const fs::path breakdown = detect::breakdownFileOf(args->results);
    if (!fs::exists(breakdown))
      throw Error(breakdown,
                  "does not exist: eval needs the breakdown gtstudio-cli detect writes "
                  "beside its results (imported results can only be scored)");
    const detect::DetectionRun run = detect::readDetectionBreakdown(breakdown);
    const fs::path models = args->models.empty() ? fs::path(run.models) : fs::path(args->models);
    std::optional<detect::BlenderSet> blenders;
    const fs::path blenderFile = detect::blenderFileOf(models);
    if (fs::exists(blenderFile))
      blenders = detect::readBlenderSet(blenderFile);
    else
      std::cerr << "note: " << blenderFile.string()
                << " does not exist: only the method without blending is evaluated (train one "
                   "with gtstudio-cli train --blender)\n";

    MethodEvaluationOptions options;
    options.match.translationTolerance = args->translationTol;
    options.match.minVisibleFraction = args->minVisible;
    options.match.modelCentres = modelCentresOf(*dataset);
    if (!run.paramsJson.empty())
      options.rules = detect::storedRunParams(run.paramsJson, breakdown).rules;
    StderrProgress progress(args->quiet);
    const double share = args->noPoseErrors ? 1.0 : 0.3;
    SubProgress methodsPart(progress, 0.0, share);
    std::vector<MethodLabelResult> results = evaluateMethods(
        *dataset, instancesOf, run, blenders ? &*blenders : nullptr, options, methodsPart);
    // Each further run: its rows beside the methods, label set by label set.
    for (const std::string& other : args->with) {
      const fs::path file = detect::breakdownFileOf(other);
      if (!fs::exists(file))
        throw Error(file, "does not exist: --with needs the breakdown gtstudio-cli detect writes");
      NullProgress quiet;
      const auto rows = evaluateAsDetected(*dataset, instancesOf,
                                           detect::readDetectionBreakdown(file), options, quiet);
      for (const MethodLabelResult& r : rows) {
        auto after = results.end();
        for (auto it = results.begin(); it != results.end(); ++it)
          if (it->labels == r.labels) after = it + 1;
        results.insert(after, r);
      }
    }
    // Pose errors per method, of its true positives under the Willow labels.
    std::vector<MethodPoseAccuracy> poses;
    if (!args->noPoseErrors) {
      std::vector<const MethodLabelResult*> willow;
      for (const MethodLabelResult& r : results)
        if (r.labels == LabelSet::Original) willow.push_back(&r);
      for (std::size_t i = 0; i < willow.size(); ++i) {
        SubProgress part(progress, share + (1 - share) * double(i) / double(willow.size()),
                         share + (1 - share) * double(i + 1) / double(willow.size()));
        NullProgress quiet;
        const Evaluation e = evaluate(*dataset, instancesOf, willow[i]->hypotheses, options.match,
                                      LabelSet::Original, quiet, ViewScope::ViewsWithHypotheses);
        poses.push_back({willow[i]->method, willow[i]->variant,
                         poseAccuracy(*dataset, instancesOf, willow[i]->hypotheses, e, part)});
      }
    }
    progress.done();
    if (!args->report.empty()) {
      // Per row: its false positives and negatives (failures.csv) and, under the Willow-Vis
      // labels, the visible fractions of found and missed (the plots); one evaluation each.
      std::vector<VisibilityHistogram> visibility;
      std::vector<std::vector<Failure>> failures;
      NullProgress quiet;
      for (const MethodLabelResult& r : results) {
        const Evaluation e = evaluate(*dataset, instancesOf, r.hypotheses, options.match, r.labels,
                                      quiet, ViewScope::ViewsWithHypotheses);
        if (r.labels == LabelSet::Vis) visibility.push_back(visibilityHistogram(instancesOf, e));
        failures.push_back(listFailures(*dataset, instancesOf, r.hypotheses, e));
      }
      writeMethodReport(args->report, results, poses, visibility, failures, args->results,
                        args->force);
    }
    if (args->json) {
      std::cout << methodReportJson(results, poses, args->results);
    } else {
      std::cout << methodTableText(results);
      if (!poses.empty()) std::cout << poseTableText(poses);
      std::cout << "views evaluated: " << run.views.size() << " of " << dataset->viewCount()
                << " (the views the detection ran on)\n";
      if (!args->report.empty()) std::cout << "wrote " << args->report << "\n";
    }
    exitCode = kOk;
  });
}

}  // namespace gts::cli
