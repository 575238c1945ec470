#pragma once
// The shards of an export (ExportOptions::shard, `export --shard K/N`) joined into the folder one
// export over every scene writes: willow/, willow-vis/, willow-20/, bop/ file for file, and
// changes.md and changes.csv written again from every shard's part of the change summary.
#include <filesystem>
#include <string>
#include <vector>

#include "gts/common/progress.h"
#include "gts/export/change_summary.h"

namespace gts {

struct ExportMergeReport {
  ChangeSummary summary;  // the whole export's
  int views = 0;
  std::size_t linkedFiles = 0, copiedFiles = 0;  // taken from the shards as they are
  std::vector<std::string> cleanup;              // what was cleaned up beside `out` first
};

// Every shard of one export, once (gts::Error naming the folder otherwise); `out` is staged and
// renamed into place when complete, `force` replacing a non-empty one only then. Progress per
// file; gts::Cancelled leaves `out` as it was.
ExportMergeReport mergeExportShards(const std::vector<std::filesystem::path>& shards,
                                    const std::filesystem::path& out, bool force,
                                    ProgressSink& progress);

}  // namespace gts
