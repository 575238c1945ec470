#pragma once
// A batch run split over machines: shard K of N takes every N-th scene of the scenes it is asked
// for (dataset order), starting with the K-th, so every scene is in exactly one shard whatever N
// is, and a shard's scenes depend on nothing but K, N and the scene list. The shards' partial
// outputs are merged into what a single run writes (gtstudio-cli merge).
#include <filesystem>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace gts {

struct Shard {
  int index = 1, count = 1;  // 1 <= index <= count
  bool whole() const { return count == 1; }
};

// "K/N" -> {K, N}; gts::Error naming the text when it is not 1 <= K <= N.
Shard parseShard(const std::string& text);
std::string toString(const Shard& shard);  // "K/N"

// Whether the scene at position `position` (0-based, in the order of the scenes asked for) is in
// `shard`.
inline bool inShard(std::size_t position, const Shard& shard) {
  return int(position % std::size_t(shard.count)) == shard.index - 1;
}

// The ids of `sceneIds` (in their order) that are in `shard`.
std::vector<int> shardScenes(const std::vector<int>& sceneIds, const Shard& shard);

// What a merge knows of one shard's output: which shard it is, of which scenes, and what must be
// the same in every shard of one run (settings, source), by name.
struct ShardRecord {
  std::filesystem::path file;  // named in errors
  Shard shard;
  std::vector<int> runScenes, shardScenes;
  std::vector<std::pair<std::string, std::string>> sameInEveryShard;  // {what, value}
};

// Checks that `shards` are every shard of one run once (none missing, none twice, all with the
// same count, scenes and settings, each holding its own scenes) and returns each scene id's
// shard index. Throws gts::Error naming the file and the problem otherwise.
std::map<int, int> checkShardSet(const std::vector<ShardRecord>& shards);

}  // namespace gts
