#pragma once
// A detection run as it is kept on disk: the BOP results CSV (the best candidate of every
// cluster, declared or not) and, beside it with the extension .json, the breakdown — per view
// the table plane, every cluster (its mask as runs, so it can be drawn again; read back, a
// cluster's pixels are its mask's), every candidate with its scores, metafeatures, poses and RANSAC
// inliers, and the rule that decided. `gtstudio-cli detect` writes it; the GUI writes it (Detection
// -> Save results as…) and reads it back with a project, so the explanation of each detection
// survives a reopen.
#include <array>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <utility>

#include "gts/dataset/hypothesis.h"
#include "gts/dataset/shard.h"
#include "gts/detect/detector.h"

namespace gts::detect {

struct DetectionRun {
  std::string models, dataset;  // where the models and the views came from
  std::string paramsJson;       // the detector's parameters (detectorParamsJson)
  std::array<double, kModalities> tolerances{};
  using ViewKey = std::pair<int, int>;  // (sceneId, viewId)
  std::map<ViewKey, std::shared_ptr<const ViewDetections>> views;
  // A shard's run (detect --shard K/N): which shard, the scenes it was given and the scenes the
  // whole run covers (in their order); shard.whole() for a run of everything.
  Shard shard;
  std::vector<int> shardSceneIds, runSceneIds;

  // The hypotheses of every view (toHypotheses), as the results CSV holds them.
  HypothesisSet hypotheses() const;
};

// The breakdown file of a results CSV: RESULTS.csv -> RESULTS.json.
std::filesystem::path breakdownFileOf(const std::filesystem::path& csv);

// Writes the CSV and its breakdown, each staged and renamed into place. Throws gts::Error.
void writeDetectionRun(const std::filesystem::path& csv, const DetectionRun& run);
// Reads a breakdown file. Throws gts::Error naming the file and what is wrong with it.
DetectionRun readDetectionBreakdown(const std::filesystem::path& json);

// The shards of one run (each read from its file) as the single run that would have detected
// them all: the same views, models, dataset and parameters, no shard. Refuses, naming the files,
// shards of different runs (count, scenes, models, dataset, parameters), a shard given twice, a
// missing shard, and a shard holding views of scenes not its own.
DetectionRun mergeDetectionShards(
    const std::vector<std::pair<std::filesystem::path, DetectionRun>>& shards);

}  // namespace gts::detect
