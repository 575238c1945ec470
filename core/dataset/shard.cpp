#include "gts/dataset/shard.h"

#include <cstdlib>

#include "gts/common/error.h"

namespace gts {

Shard parseShard(const std::string& text) {
  const std::size_t slash = text.find('/');
  auto whole = [](const std::string& s, int& out) {
    if (s.empty() || s.size() > 6 || s.find_first_not_of("0123456789") != std::string::npos)
      return false;
    out = std::atoi(s.c_str());
    return true;
  };
  Shard s;
  if (slash == std::string::npos || !whole(text.substr(0, slash), s.index) ||
      !whole(text.substr(slash + 1), s.count) || s.count < 1 || s.index < 1 || s.index > s.count)
    throw Error("--shard \"" + text + "\" is not K/N with 1 <= K <= N (e.g. 2/8)");
  return s;
}

std::string toString(const Shard& shard) {
  return std::to_string(shard.index) + "/" + std::to_string(shard.count);
}

std::vector<int> shardScenes(const std::vector<int>& sceneIds, const Shard& shard) {
  std::vector<int> out;
  for (std::size_t i = 0; i < sceneIds.size(); ++i)
    if (inShard(i, shard)) out.push_back(sceneIds[i]);
  return out;
}

std::map<int, int> checkShardSet(const std::vector<ShardRecord>& shards) {
  if (shards.empty()) throw Error("merge: no shards given");
  const ShardRecord& first = shards.front();
  std::map<int, std::filesystem::path> seen;
  std::map<int, int> owner;
  for (const ShardRecord& r : shards) {
    auto differs = [&](const std::string& what) {
      throw Error(r.file, "is not a shard of the same run as " + first.file.string() + " (" + what +
                              " differ)");
    };
    if (r.shard.whole()) throw Error(r.file, "is not a shard (--shard K/N writes shards)");
    if (r.shard.count != first.shard.count) differs("shard counts");
    if (r.runScenes != first.runScenes) differs("the run's scenes");
    if (r.sameInEveryShard.size() != first.sameInEveryShard.size()) differs("the kinds of run");
    for (std::size_t i = 0; i < r.sameInEveryShard.size(); ++i)
      if (r.sameInEveryShard[i] != first.sameInEveryShard[i]) differs(r.sameInEveryShard[i].first);
    if (r.shardScenes != shardScenes(r.runScenes, r.shard))
      throw Error(r.file, "lists scenes that are not those of shard " + toString(r.shard));
    const auto [at, fresh] = seen.emplace(r.shard.index, r.file);
    if (!fresh)
      throw Error(r.file,
                  "is shard " + toString(r.shard) + " again (as " + at->second.string() + ")");
    for (int id : r.shardScenes)
      owner[id] = r.shard.index;
  }
  for (int k = 1; k <= first.shard.count; ++k)
    if (!seen.count(k))
      throw Error("merge: shard " + std::to_string(k) + "/" + std::to_string(first.shard.count) +
                  " is missing (given: " + std::to_string(seen.size()) + " of " +
                  std::to_string(first.shard.count) + ")");
  return owner;
}

}  // namespace gts
