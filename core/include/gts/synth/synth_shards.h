#pragma once
// The shards of a generated dataset (synth --shard K/N, SynthOptions::shard) joined into the
// dataset one run writes: same files, same bytes.
#include <filesystem>
#include <string>
#include <vector>

#include "gts/synth/synthesize.h"

namespace gts {

// What a shard's manifest says of it (JSON text), and back.
std::string synthSummaryJson(const SynthSummary& summary);
SynthSummary synthSummaryFromJson(const std::string& json);

// Joins the shards' folders (every shard of one run once; gts::Error naming the folder
// otherwise) into `out`, staged and renamed into place when complete (`force` replaces a
// non-empty `out` then, never before). Returns the whole dataset's summary. Progress per file;
// gts::Cancelled leaves `out` as it was.
SynthSummary mergeSynthShards(const std::vector<std::filesystem::path>& shards,
                              const std::filesystem::path& out, bool force, ProgressSink& progress);

}  // namespace gts
