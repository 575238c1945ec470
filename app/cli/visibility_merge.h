#pragma once
// `gtstudio-cli merge visibility`: shards' JSON reports into the whole run's report.
#include <filesystem>
#include <vector>

namespace gts::cli {

// Joins the shard reports `files` (every shard of one run, once) into `out` (.csv or .json,
// written atomically) and returns the number of views. Throws gts::Error naming the file when a
// shard is missing, given twice, of another run or not a shard's report.
int mergeVisibilityReports(const std::vector<std::filesystem::path>& files,
                           const std::filesystem::path& out);

}  // namespace gts::cli
