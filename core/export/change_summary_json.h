#pragma once
// A change summary as JSON and back (private to core/export): an export shard's manifest carries
// its part of the summary, from which `merge export` writes the whole run's changes.md and
// changes.csv. Every field round-trips exactly (fractions as JSON doubles).
#include <nlohmann/json.hpp>

#include "gts/export/change_summary.h"

namespace gts::detail {

nlohmann::json changeSummaryJson(const ChangeSummary& summary);
// Throws nlohmann::json::exception or gts::Error on a bad document.
ChangeSummary changeSummaryFromJson(const nlohmann::json& j);

}  // namespace gts::detail
