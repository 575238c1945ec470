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

}  // namespace gts
