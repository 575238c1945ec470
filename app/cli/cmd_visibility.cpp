// gtstudio-cli visibility: automatic visibility of every ground-truth instance of a dataset
// (rendered models vs observed depth), auto labels under a policy, the instances that need
// review, and - when the dataset carries its own visible fractions, as synthetic ones do - the
// accuracy against them. Only reports: the dataset's labels on disk are not changed.
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "commands.h"
#include "gts/common/numbers.h"
#include "gts/dataset/shard.h"
#include "gts/io/atomic_file.h"
#include "gts/io/open_dataset.h"
#include "gts/visibility/accuracy.h"
#include "stderr_progress.h"
#include "visibility_report.h"

namespace gts::cli {

namespace {

const VisibilityLabel kLabels[] = {VisibilityLabel::Visible, VisibilityLabel::Partial,
                                   VisibilityLabel::FullyOccluded, VisibilityLabel::Ignore};

std::string percent(double fraction) {
  return formatFixed(fraction * 100, 1) + " %";
}

void printSummary(const Dataset& d, const DatasetVisibility& r) {
  std::map<VisibilityLabel, int> labels;
  int skipped = 0;
  double compute = 0, load = 0;
  for (const ViewResult& v : r.views) {
    compute += v.computeSeconds;
    load += v.loadSeconds;
    for (const InstanceResult& i : v.instances)
      i.computed ? ++labels[i.autoLabel] : ++skipped;
  }
  const double views = std::max<double>(1, r.views.size());
  std::cout << "dataset:      " << d.root().string() << " (" << d.format() << ")\n"
            << "rule:         " << toString(r.options.rule) << " (no-depth fill "
            << r.options.fillRadius << " px, grazing " << formatGeneral(r.options.grazingDeg, 6)
            << " deg), delta " << formatGeneral(r.options.delta * 1000, 6) << " mm, sensitivity at";
  for (double delta : r.options.sensitivityDeltas)
    std::cout << " " << formatGeneral(delta * 1000, 6);
  std::cout << " mm\n"
            << "views:        " << r.views.size() << " in " << formatFixed(r.seconds, 2) << " s on "
            << r.threads << " thread(s), " << formatFixed(r.seconds / views * 1000, 1)
            << " ms per view overall; per view and thread: computing "
            << formatFixed(compute / views * 1000, 1) << " ms, loading "
            << formatFixed(load / views * 1000, 1) << " ms\n"
            << "instances:    " << r.instanceCount() << " computed";
  if (skipped > 0) std::cout << ", " << skipped << " skipped (no mesh)";
  std::cout << "\nauto labels: ";
  for (VisibilityLabel l : kLabels)
    std::cout << " " << toString(l) << "=" << labels[l];
  std::cout << "\nneeds review: " << r.needsReviewCount() << "\n";
  for (const std::string& n : r.notes)
    std::cout << "note:         " << n << "\n";
}

void printAccuracy(const AccuracyReport& a) {
  std::cout << "accuracy against the dataset's own visible fractions (" << a.instances
            << " instances):\n";
  auto row = [](const char* name, const RuleAccuracy& r) {
    std::cout << "  " << name << " MAE " << formatFixed(r.meanAbsError, 4) << ", max error "
              << formatFixed(r.maxAbsError, 3) << ", fully-occluded "
              << percent(r.fullyOccluded.accuracy()) << " (" << r.fullyOccluded.falsePositive
              << " false, " << r.fullyOccluded.falseNegative << " missed), Willow-20 "
              << percent(r.willow20.accuracy()) << " (" << r.willow20.falsePositive
              << " wrongly in, " << r.willow20.falseNegative << " wrongly out)\n";
  };
  row("bop:           ", a.bop);
  row("occluder-aware:", a.occluderAware);
  const RuleAccuracy& r = a.ofRule();
  auto met = [](bool ok) { return ok ? "met" : "NOT met"; };
  std::cout << "target MAE <= " << formatGeneral(a.targets.maxMeanAbsError, 6) << ": "
            << formatFixed(r.meanAbsError, 4) << " " << met(a.maeMet()) << "\n"
            << "target fully-occluded >= " << percent(a.targets.minFullyOccludedAccuracy) << ": "
            << percent(r.fullyOccluded.accuracy()) << " " << met(a.fullyOccludedMet()) << "\n"
            << "target Willow-20 >= " << percent(a.targets.minWillow20Accuracy) << ": "
            << percent(r.willow20.accuracy()) << " " << met(a.willow20Met()) << "\n";
  // Would checking only the flagged instances fix every label error (review.h)?
  const ReviewAccuracy& v = a.review;
  std::cout << "review flags: " << v.flagged << " of " << v.instances << " instances ("
            << percent(v.share()) << "); " << v.flaggedErrors << " of " << v.labelErrors
            << " label errors flagged (fully-occluded or Willow-20 decision wrong, or fraction "
               "off by more than "
            << formatGeneral(kLabelErrorFraction, 3) << ")\n"
            << "target review recall >= " << percent(a.targets.minReviewRecall) << ": "
            << percent(v.recall()) << " " << met(a.reviewRecallMet()) << "\n"
            << "target flagged share <= " << percent(a.targets.maxReviewShare) << ": "
            << percent(v.share()) << " " << met(a.reviewShareMet()) << "\n";
}

}  // namespace

void addVisibilityCommand(CLI::App& app, int& exitCode) {
  struct Args {
    std::string dataset, rule = "occluder-aware", report, shard;
    double deltaMm = 15.0;
    int threads = 0, fillRadius = 16;
    double grazingDeg = 75.0;
    double fullyBelow = 0.01, partialBelow = 0.95, twenty = 0.2, margin = 0.0;
    std::vector<double> ignoreBand;
    bool quiet = false, force = false;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "visibility",
      "Compute every ground-truth instance's visibility from its rendered model and the "
      "observed depth; print auto-label counts, instances needing review and (when the dataset "
      "has its own fractions) the accuracy. The dataset is not changed.");
  cmd->add_option("DATASET", args->dataset, "Dataset folder (Willow/Challenge, BOP)")->required();
  cmd->add_option("--delta", args->deltaMm, "Depth tolerance in mm (BOP: 15)")
      ->check(CLI::Range(0.1, 1000.0))
      ->capture_default_str();
  cmd->add_option("--rule", args->rule, "The fraction that drives the auto label")
      ->check(CLI::IsMember({"bop", "occluder-aware"}))
      ->capture_default_str();
  cmd->add_option("--report", args->report, "Write per-instance rows to FILE.csv or FILE.json");
  cmd->add_flag("--force", args->force, "Replace an existing --report file");
  cmd->add_option("--threads", args->threads, "Views computed at once (0 = all cores)")
      ->check(CLI::Range(0, 256))
      ->capture_default_str();
  cmd->add_option("--fill-radius", args->fillRadius,
                  "Occluder-aware rule: resolve a pixel without depth from its neighbours up to "
                  "this many pixels away (0 = count it visible)")
      ->check(CLI::Range(0, 200))
      ->capture_default_str();
  cmd->add_option("--grazing", args->grazingDeg,
                  "Occluder-aware rule: a pixel without depth where the model is steeper than "
                  "this many degrees to the ray counts visible")
      ->check(CLI::Range(0.0, 90.0))
      ->capture_default_str();
  cmd->add_option("--fully-occluded-below", args->fullyBelow,
                  "Policy: FullyOccluded below this visible fraction")
      ->capture_default_str();
  cmd->add_option("--partial-below", args->partialBelow,
                  "Policy: Partial below this fraction, Visible at or above")
      ->capture_default_str();
  cmd->add_option("--ignore-band", args->ignoreBand, "Policy: Ignore for fractions in [FROM, TO)")
      ->expected(2);
  cmd->add_option("--willow20", args->twenty, "Willow-20 threshold")->capture_default_str();
  cmd->add_option("--review-margin", args->margin,
                  "Also flag fractions this close to a threshold for review (0 = off)")
      ->capture_default_str();
  cmd->add_option("--shard", args->shard,
                  "Compute only shard K of N: every N-th scene from the K-th (merge visibility "
                  "joins the shards' JSON reports into the whole run's report)");
  cmd->add_flag("--quiet,-q", args->quiet, "No progress on stderr");
  cmd->callback([args, &exitCode]() {
    const std::filesystem::path report = args->report;
    if (!report.empty() && report.extension() != ".csv" && report.extension() != ".json")
      throw Error(report, "a report must be a .csv or .json file");
    const Shard shard = args->shard.empty() ? Shard{} : parseShard(args->shard);
    if (!shard.whole() && report.extension() != ".json")
      throw Error("visibility --shard " + args->shard +
                  ": a shard needs --report FILE.json, which merge visibility reads (the merge "
                  "writes the CSV)");
    // Checked before the (long) run, and the file is replaced atomically after it.
    if (!report.empty() && !args->force && std::filesystem::exists(report))
      throw Error(report, "exists already (use --force to replace it)");
    DatasetVisibilityOptions o;
    o.delta = args->deltaMm / 1000.0;
    o.rule = visibilityRuleFromString(args->rule);
    o.threads = args->threads;
    o.fillRadius = args->fillRadius;
    o.grazingDeg = args->grazingDeg;
    o.policy.fullyOccludedBelow = args->fullyBelow;
    o.policy.partialBelow = args->partialBelow;
    o.policy.twentyThreshold = args->twenty;
    o.policy.reviewMargin = args->margin;
    if (args->ignoreBand.size() == 2)
      o.policy.ignore = LabelPolicy::Band{args->ignoreBand[0], args->ignoreBand[1]};
    o.policy.validate();

    auto dataset = openDataset(args->dataset);
    ReportShard part{shard, {}, {}};
    for (const SceneInfo& s : dataset->scenes())
      part.runScenes.push_back(s.id);
    if (!shard.whole()) {
      part.shardScenes = shardScenes(part.runScenes, shard);
      o.onlyScenes = part.shardScenes;
    }
    StderrProgress progress(args->quiet);
    const DatasetVisibility result = computeDatasetVisibility(*dataset, o, progress);
    progress.done();
    const AccuracyReport accuracy = scoreAccuracy(result);
    printSummary(*dataset, result);
    if (!shard.whole())
      std::cout << "shard:        " << toString(shard) << ", " << part.shardScenes.size() << " of "
                << part.runScenes.size() << " scenes\n";
    if (accuracy.instances > 0)
      printAccuracy(accuracy);
    else
      std::cout << "accuracy:     not scored (the dataset has no visible fractions of its own)\n";
    if (!report.empty()) {
      writeTextAtomically(report, report.extension() == ".csv"
                                      ? visibilityReportCsv(sceneNamesOf(*dataset), result)
                                      : visibilityReportJson(*dataset, result, accuracy, part));
      std::cout << "report:       " << report.string() << "\n";
    }
    exitCode = kOk;
    const int skipped = result.skippedInstanceCount();
    if (skipped > 0) {
      std::cerr << "gtstudio-cli: " << skipped << " instance(s) were not computed (exit code 3):\n";
      for (const std::string& n : result.notes)
        std::cerr << "  " << n << "\n";
      exitCode = kIncomplete;
    }
  });
}

}  // namespace gts::cli
