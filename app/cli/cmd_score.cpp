// gtstudio-cli score: precision / recall / F of a detector's results against the dataset's labels
// under the three label sets of the paper's Table IX, side by side: Original (every labelled
// instance counts), Vis (fully occluded instances are not present) and Twenty (instances below
// 20 % visible are don't-care: detecting them is neither a true nor a false positive). Given a
// project file instead of a dataset, it scores the project's corrected ground truth. Results of
// the built-in detector (a breakdown RESULTS.json beside RESULTS.csv) are scored on the views the
// detection ran on, as the GUI does: a run on some scenes does not miss every object of the rest.
#include <cstdio>
#include <iomanip>
#include <iostream>
#include <locale>
#include <optional>
#include <set>
#include <sstream>

#include "commands.h"
#include "ground_truth_source.h"
#include "gts/common/numbers.h"
#include "gts/detect/breakdown.h"
#include "gts/eval/evaluate.h"
#include "gts/eval/pose_accuracy.h"
#include "gts/io/bop_results.h"
#include "stderr_progress.h"

namespace gts::cli {

void addScoreCommand(CLI::App& app, int& exitCode) {
  struct Args {
    std::string dataset, results;
    double translationTol = 0.03, minScore = -1e300, minVisible = 0.2;
    std::string targets;
    bool perScene = false, quiet = false, allViews = false, noPoseErrors = false;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "score",
      "Precision, recall and F of detection results (BOP CSV) against the dataset's "
      "labels, as Willow / Willow-Vis / Willow-20 side by side");
  cmd->add_option("SOURCE", args->dataset,
                  "Dataset folder, or a project (*.gtsproj) to score its corrected labels")
      ->required();
  cmd->add_option("--results,-r", args->results, "BOP results file (scene_id,im_id,obj_id,...)")
      ->required();
  cmd->add_option("--translation-tol", args->translationTol,
                  "Largest distance of the model centres for a match, metres (default 0.03)");
  cmd->add_option("--min-score", args->minScore, "Hypotheses scoring below are not declared");
  cmd->add_option("--min-visible", args->minVisible,
                  "Twenty: the visible fraction an instance needs to count (default 0.2)");
  cmd->add_flag("--scenes", args->perScene, "Also print the figures of every scene");
  auto* all = cmd->add_flag("--all-views", args->allViews,
                            "Score every view of the dataset: a view without results misses all "
                            "its objects (by default only the views the results cover count)");
  cmd->add_option("--targets", args->targets,
                  "BOP test targets file (test_targets_bop19.json): score the views it lists")
      ->excludes(all);
  cmd->add_flag("--no-pose-errors", args->noPoseErrors,
                "Skip the pose errors of the true positives (they render every model twice)");
  cmd->add_flag("--quiet,-q", args->quiet, "No progress on stderr");
  cmd->callback([args, &exitCode]() {
    const GroundTruthSource truth = openGroundTruth(args->dataset, "scoring");
    const std::shared_ptr<const Dataset>& dataset = truth.dataset;
    const InstancesOf instancesOf = truth.instancesOf();
    BopResults results = readBopResults(args->results);
    for (const auto& note : results.notes)
      std::cerr << "note: " << note << "\n";
    // Which views count. A results file on part of a dataset (one scene, a shard, a quick trial)
    // must not miss every object of the others: by default the views the results cover are
    // scored - for a detection run, the views its breakdown lists (those where it found nothing
    // too, which have no row); a BOP targets file names them instead; --all-views scores all.
    ViewScope scope = ViewScope::ViewsWithHypotheses;
    std::string which;
    const std::filesystem::path breakdown = detect::breakdownFileOf(args->results);
    if (args->allViews) {
      scope = ViewScope::AllViews;
      which = "every view of the dataset (a view without results misses all its objects)";
    } else if (!args->targets.empty()) {
      const auto targets = readBopTargetViews(args->targets);
      const std::set<HypothesisSet::ViewKey> wanted(targets.begin(), targets.end());
      for (const auto& key : results.hypotheses.viewKeys())
        if (!wanted.count(key)) results.hypotheses.eraseView(key.first, key.second);
      for (const auto& key : targets)
        if (!results.hypotheses.hasView(key.first, key.second))
          results.hypotheses.setView(key.first, key.second, {});
      which = "the views " + args->targets + " lists";
    } else if (std::filesystem::exists(breakdown)) {
      const detect::DetectionRun run = detect::readDetectionBreakdown(breakdown);
      for (const auto& entry : run.views)
        if (!results.hypotheses.hasView(entry.first.first, entry.first.second))
          results.hypotheses.setView(entry.first.first, entry.first.second, {});
      which = "the views the detection ran on (listed in " + breakdown.string() + ")";
    } else {
      which =
          "the views the results cover (--targets FILE: the views a BOP targets file lists; "
          "--all-views: every view)";
    }
    MatchOptions options;
    options.translationTolerance = args->translationTol;
    options.minScore = args->minScore;
    options.minVisibleFraction = args->minVisible;
    StderrProgress progress(args->quiet);
    std::printf("%-10s %7s %7s %7s %8s %10s %8s %8s\n", "labels", "TP", "FP", "FN", "ignored",
                "precision", "recall", "F");
    std::vector<std::pair<LabelSet, Evaluation>> all;
    const double share = args->noPoseErrors ? 1.0 / 3.0 : 0.1;
    for (LabelSet set : {LabelSet::Original, LabelSet::Vis, LabelSet::Twenty}) {
      SubProgress part(progress, all.size() * share, (all.size() + 1) * share);
      all.emplace_back(
          set, evaluate(*dataset, instancesOf, results.hypotheses, options, set, part, scope));
    }
    std::optional<PoseAccuracy> poses;
    if (!args->noPoseErrors) {
      SubProgress part(progress, 3 * share, 1.0);
      poses = poseAccuracy(*dataset, instancesOf, results.hypotheses, all.front().second, part);
    }
    progress.done();
    for (const auto& [set, e] : all) {
      const Counts& c = e.total;
      // Streams in the classic locale and the shared number formatting: no decimal commas.
      std::ostringstream row;
      row.imbue(std::locale::classic());
      row << std::left << std::setw(10) << toString(set) << std::right << " " << std::setw(7)
          << c.truePositives << " " << std::setw(7) << c.falsePositives << " " << std::setw(7)
          << c.falseNegatives << " " << std::setw(8) << c.ignored << " " << std::setw(10)
          << formatFixed(c.precision(), 4) << " " << std::setw(8) << formatFixed(c.recall(), 4)
          << " " << std::setw(8) << formatFixed(c.f1(), 4) << "\n";
      std::cout << row.str();
    }
    // Detections on imposters (the same hypotheses under every label set: take the first).
    {
      const Counts& c = all.front().second.total;
      const int declared = c.truePositives + c.falsePositives + c.ignored;
      std::ostringstream row;
      row.imbue(std::locale::classic());
      if (dataset->imposters.empty())
        row << "imposters: the dataset records none\n";
      else
        row << "imposters: " << c.onImposters << " of " << declared
            << " declared detections stand on one of the " << dataset->imposters.size()
            << " recorded imposters ("
            << formatFixed(declared > 0 ? 100.0 * c.onImposters / declared : 0.0, 2) << " %)\n";
      std::cout << row.str();
    }
    {
      std::ostringstream row;
      row.imbue(std::locale::classic());
      row << "views evaluated: " << all.front().second.views.size() << " of "
          << dataset->viewCount() << " - " << which << "\n";
      std::cout << row.str();
    }
    if (poses) std::cout << poseAccuracyText(*poses);
    if (args->perScene) {
      for (const auto& [set, e] : all)
        for (const auto& s : e.scenes) {
          std::ostringstream row;
          row.imbue(std::locale::classic());
          row << "  " << std::left << std::setw(8) << toString(set) << " scene " << std::setw(4)
              << s.sceneId << " P " << formatFixed(s.counts.precision(), 4) << "  R "
              << formatFixed(s.counts.recall(), 4) << "  F " << formatFixed(s.counts.f1(), 4)
              << "\n";
          std::cout << row.str();
        }
    }
    if (!all.front().second.unknownViews.empty())
      std::cerr << "warning: " << all.front().second.unknownViews.size()
                << " views in the results are not in the dataset and were not scored\n";
    exitCode = kOk;
  });
}

}  // namespace gts::cli
