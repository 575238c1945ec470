#pragma once
// The per-instance report of `gtstudio-cli visibility --report`: CSV or JSON text.
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

#include "gts/dataset/shard.h"
#include "gts/visibility/accuracy.h"
#include "gts/visibility/dataset_visibility.h"

namespace gts::cli {

// One row per instance: scene, view, object, k, source fraction, both rules' fractions, the
// driving rule's fraction at each sensitivity delta, auto label, review flag and reason.
// `sceneNames` are indexed by ViewResult::sceneIndex.
std::string visibilityReportCsv(const std::vector<std::string>& sceneNames,
                                const DatasetVisibility& result);
std::vector<std::string> sceneNamesOf(const Dataset& dataset);

// Which shard a report is of (--shard K/N): its scenes and the run's. A whole run's is `{}`.
struct ReportShard {
  Shard shard;
  std::vector<int> shardScenes, runScenes;
};

// The same rows as objects (with every count the CSV has), the run's settings, summary and (when
// scored) accuracy; a shard's report also says which shard it is, and is what
// `merge visibility` reads.
std::string visibilityReportJson(const Dataset& dataset, const DatasetVisibility& result,
                                 const AccuracyReport& accuracy, const ReportShard& shard = {});
nlohmann::json accuracyJson(const AccuracyReport& accuracy);

}  // namespace gts::cli
