// merge export (gts/export/export_shards.h): the shards' folders are joined file for file by the
// shard-folder merge; only the change summary is the export's own to join. Each scene's part of it
// comes from the shard that exported the scene, in the dataset's scene order, as one export
// records it view by view.
#include "gts/export/export_shards.h"

#include <algorithm>
#include <map>

#include "change_summary_json.h"
#include "export_facts.h"
#include "gts/common/error.h"
#include "gts/export/export.h"
#include "gts/io/atomic_file.h"
#include "gts/io/shard_folder.h"
#include "gts/io/staged_folder.h"

namespace fs = std::filesystem;

namespace gts {

namespace {

struct ShardPart {
  detail::ExportFacts facts;
  ChangeSummary summary;
};

ShardPart partOf(const ShardManifest& m) {
  try {
    const nlohmann::json j = nlohmann::json::parse(m.summary);
    return {detail::exportFactsFromJson(j.at("facts")),
            detail::changeSummaryFromJson(j.at("changes"))};
  } catch (const std::exception& e) {
    throw Error(m.record.file / ShardManifest::kFileName,
                std::string("has no valid export summary: ") + e.what());
  }
}

}  // namespace

ExportMergeReport mergeExportShards(const std::vector<fs::path>& shards, const fs::path& out,
                                    bool force, ProgressSink& progress) {
  std::map<int, int> owner;
  const std::vector<ShardManifest> manifests = readShardSet(shards, "export", out, &owner);
  std::vector<ShardPart> parts;
  for (const ShardManifest& m : manifests)
    parts.push_back(partOf(m));
  std::map<int, std::size_t> partOfShard;  // shard index -> position in `parts`
  for (std::size_t i = 0; i < manifests.size(); ++i)
    partOfShard[manifests[i].record.shard.index] = i;
  auto ownerPart = [&](int sceneId) -> const ShardPart& {
    return parts[partOfShard.at(owner.at(sceneId))];
  };

  detail::ExportFacts facts = parts.front().facts;
  facts.views = facts.computed = facts.kept = 0;
  facts.notes.clear();
  ExportMergeReport report;
  ChangeSummary& summary = report.summary;
  for (const ShardPart& p : parts) {
    facts.views += p.facts.views;
    facts.computed += p.facts.computed;
    facts.kept += p.facts.kept;
    // Notes name the dataset's meshes that could not be used, which every shard sees alike.
    for (const std::string& n : p.facts.notes)
      if (std::find(facts.notes.begin(), facts.notes.end(), n) == facts.notes.end())
        facts.notes.push_back(n);
    summary.total.add(p.summary.total);
  }
  for (const SceneChanges& scene : parts.front().summary.scenes) {
    if (!owner.count(scene.sceneId))
      throw Error(manifests.front().record.file,
                  "lists scene " + std::to_string(scene.sceneId) + ", which no shard exported");
    const ChangeSummary& own = ownerPart(scene.sceneId).summary;
    const auto at = std::find_if(own.scenes.begin(), own.scenes.end(),
                                 [&](const SceneChanges& s) { return s.sceneId == scene.sceneId; });
    summary.scenes.push_back(at != own.scenes.end() ? *at : scene);
    for (const InstanceChange& c : own.changes)
      if (c.sceneId == scene.sceneId) summary.changes.push_back(c);
    for (const LabelContradiction& c : own.contradictions)
      if (c.sceneId == scene.sceneId) summary.contradictions.push_back(c);
  }
  report.views = facts.views;

  StagedFolder staged(out, force, "merge");
  report.cleanup = staged.notes();
  const FolderMergeCounts n = mergeShardFolders(
      manifests, staged.path(), {ExportLayout::kChangesMd, ExportLayout::kChangesCsv}, progress);
  report.linkedFiles = n.linked;
  report.copiedFiles = n.copied;
  writeTextAtomically(staged.path() / ExportLayout::kChangesMd,
                      summary.toMarkdown(detail::preambleLines(facts)));
  writeTextAtomically(staged.path() / ExportLayout::kChangesCsv, summary.toCsv());
  progress.throwIfCancelled();
  staged.commit();
  return report;
}

}  // namespace gts
