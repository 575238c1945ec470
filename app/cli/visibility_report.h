#pragma once
// The per-instance report of `gtstudio-cli visibility --report`: CSV or JSON text.
#include <string>

#include "gts/visibility/accuracy.h"
#include "gts/visibility/dataset_visibility.h"

namespace gts::cli {

// One row per instance: scene, view, object, k, source fraction, both rules' fractions, the
// driving rule's fraction at each sensitivity delta, auto label, review flag and reason.
std::string visibilityReportCsv(const Dataset& dataset, const DatasetVisibility& result);
// The same rows as objects, with the run's settings, summary and (when scored) accuracy.
std::string visibilityReportJson(const Dataset& dataset, const DatasetVisibility& result,
                                 const AccuracyReport& accuracy);

}  // namespace gts::cli
