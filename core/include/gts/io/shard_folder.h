#pragma once
// The output folder of one shard of a batch run that writes datasets (`synth --shard K/N`,
// `export --shard K/N`): the shard's part of the dataset(s), laid out as the whole run lays them
// out, and a manifest at its root that says which shard of which run it is. `merge` joins the
// shards' folders into the folder one run writes.
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "gts/common/progress.h"
#include "gts/dataset/shard.h"

namespace gts {

struct ShardManifest {
  static constexpr const char* kFileName = "gtstudio-shard.json";
  std::string kind;     // the command that wrote the shard: "synth", "export"
  ShardRecord record;   // record.file: the shard's folder
  std::string summary;  // the command's own summary of the shard (JSON text)
};

void writeShardManifest(const std::filesystem::path& folder, const ShardManifest& manifest);
// gts::Error naming the folder when it holds no manifest of a `kind` shard, or a bad one.
ShardManifest readShardManifest(const std::filesystem::path& folder, const std::string& kind);
// The manifests of the `kind` shards in `folders`, checked to be every shard of one run
// (checkShardSet, whose scene -> shard map goes to `owner` when given) with `out` neither inside
// one nor holding one (a merge would read its own output); gts::Error naming the folder if not.
std::vector<ShardManifest> readShardSet(const std::vector<std::filesystem::path>& folders,
                                        const std::string& kind, const std::filesystem::path& out,
                                        std::map<int, int>* owner = nullptr);

struct FolderMergeCounts {
  std::size_t linked = 0, copied = 0;  // files taken from the shards as they are
  std::size_t joined = 0;              // index files written from every shard's part
};

// Joins the shards' folders into `out` (a staged folder's working path; the manifests are left
// out): every file of every shard at its own path, hard-linked where the file system allows and
// copied where not. A file that more than one shard holds must be the same bytes in each (the
// models every shard of an export writes, BOP's camera.json), except the index files that
// hold each shard's part, which are joined: the label sidecar (labels, and imposters in the
// run's scene order), BOP's models_info.json, and BOP's camera.json (the first scene's shard's,
// when every shard's views have one size). Paths in `skip` (relative to a shard's root)
// are left to the caller. Throws gts::Error naming both files when shards disagree on a file;
// reports progress per file and throws gts::Cancelled when asked to stop.
FolderMergeCounts mergeShardFolders(const std::vector<ShardManifest>& shards,
                                    const std::filesystem::path& out,
                                    const std::vector<std::filesystem::path>& skip,
                                    ProgressSink& progress);

}  // namespace gts
