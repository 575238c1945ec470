#include "gts/synth/synth_shards.h"

#include <nlohmann/json.hpp>

#include "gts/common/error.h"
#include "gts/io/shard_folder.h"
#include "gts/io/staged_folder.h"

namespace gts {

std::string synthSummaryJson(const SynthSummary& s) {
  return nlohmann::json{{"objects", s.objects},
                        {"scenes", s.scenes},
                        {"views", s.views},
                        {"instances", s.instances},
                        {"fully_occluded", s.fullyOccluded}}
      .dump();
}

SynthSummary synthSummaryFromJson(const std::string& text) {
  const nlohmann::json j = nlohmann::json::parse(text);
  SynthSummary s;
  s.objects = j.at("objects").get<int>();
  s.scenes = j.at("scenes").get<int>();
  s.views = j.at("views").get<int>();
  s.instances = j.at("instances").get<int>();
  s.fullyOccluded = j.at("fully_occluded").get<int>();
  return s;
}

SynthSummary mergeSynthShards(const std::vector<std::filesystem::path>& shards,
                              const std::filesystem::path& out, bool force,
                              ProgressSink& progress) {
  const std::vector<ShardManifest> manifests = readShardSet(shards, "synth", out);
  SynthSummary total;
  for (const ShardManifest& m : manifests) {
    try {
      const SynthSummary s = synthSummaryFromJson(m.summary);
      total.objects += s.objects;
      total.scenes += s.scenes;
      total.views += s.views;
      total.instances += s.instances;
      total.fullyOccluded += s.fullyOccluded;
    } catch (const nlohmann::json::exception& e) {
      throw Error(m.record.file / ShardManifest::kFileName,
                  std::string("has no valid synth summary: ") + e.what());
    }
  }
  StagedFolder staged(out, force, "merge");
  mergeShardFolders(manifests, staged.path(), {}, progress);
  progress.throwIfCancelled();
  staged.commit();
  total.notes = staged.notes();
  return total;
}

}  // namespace gts
