// Shard folders and their merge (gts/io/shard_folder.h). The merge takes files as they are -
// hard links cost neither time nor space - and writes only the index files each shard holds a
// part of, through the same writers the whole run uses, so the joined files are its bytes too.
#include "gts/io/shard_folder.h"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "bop_json.h"
#include "gts/common/error.h"
#include "gts/io/atomic_file.h"
#include "gts/io/convert.h"
#include "gts/io/label_sidecar.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace gts {

namespace {

constexpr const char* kFormat = "gtstudio-shard";

bool sameBytes(const fs::path& a, const fs::path& b) {
  if (fs::file_size(a) != fs::file_size(b)) return false;
  std::ifstream fa(a, std::ios::binary), fb(b, std::ios::binary);
  std::vector<char> ba(1 << 16), bb(1 << 16);
  while (fa && fb) {
    fa.read(ba.data(), std::streamsize(ba.size()));
    fb.read(bb.data(), std::streamsize(bb.size()));
    if (fa.gcount() != fb.gcount() || !std::equal(ba.begin(), ba.begin() + fa.gcount(), bb.begin()))
      return false;
  }
  return fa.eof() && fb.eof();
}

// A hard link where the file system allows one, a copy where not (another file system, FAT).
bool linkOrCopy(const fs::path& from, const fs::path& to) {
  std::error_code ec;
  fs::create_hard_link(from, to, ec);
  if (!ec) return true;
  fs::copy_file(from, to, ec);
  if (ec) throw Error(to, "cannot be written from " + from.string() + ": " + ec.message());
  return false;
}

bool isModelsInfo(const fs::path& rel) {
  return rel.filename() == "models_info.json" && rel.parent_path().filename() == "models";
}

bool sameImposter(const ImposterPlacement& a, const ImposterPlacement& b) {
  return a.sceneId == b.sceneId && a.name == b.name &&
         a.modelToScene.matrix() == b.modelToScene.matrix() && a.bounds.min() == b.bounds.min() &&
         a.bounds.max() == b.bounds.max();
}

// The label sidecars of one dataset folder (`rel`) of every shard, joined.
void joinSidecars(const std::vector<ShardManifest>& shards, const fs::path& rel,
                  const fs::path& out) {
  LabelSidecar merged;
  std::vector<LabelSidecar> parts;
  for (std::size_t s = 0; s < shards.size(); ++s) {
    const fs::path root = shards[s].record.file / rel;
    parts.push_back(LabelSidecar::read(root));
    const LabelSidecar& p = parts.back();
    const fs::path file = root / LabelSidecar::kFileName;
    if (s == 0) {
      merged.gravity = p.gravity;
      merged.generator = p.generator;
    } else if (p.generator != merged.generator ||
               p.gravity.has_value() != merged.gravity.has_value() ||
               (p.gravity && *p.gravity != *merged.gravity)) {
      throw Error(file,
                  "differs in its generator or gravity from the first shard's: the shards "
                  "are not of one run");
    }
    for (const auto& [key, entry] : p.labels) {
      const auto [at, fresh] = merged.labels.emplace(key, entry);
      if (!fresh && (at->second.label != entry.label || at->second.provenance != entry.provenance))
        throw Error(file, "labels an instance of scene " + std::to_string(std::get<0>(key)) +
                              " that another shard labels differently");
    }
  }
  // Every shard of an export carries the whole dataset's imposters; a synth shard only its
  // scenes'. Alike in every shard: kept as they are; else each scene's from its shard, in the
  // run's scene order.
  const bool alike = std::all_of(parts.begin(), parts.end(), [&](const LabelSidecar& p) {
    return p.imposters.size() == parts[0].imposters.size() &&
           std::equal(p.imposters.begin(), p.imposters.end(), parts[0].imposters.begin(),
                      sameImposter);
  });
  if (alike) {
    merged.imposters = parts[0].imposters;
  } else {
    for (int scene : shards.front().record.runScenes)
      for (const LabelSidecar& p : parts)
        for (const ImposterPlacement& i : p.imposters)
          if (i.sceneId == scene) merged.imposters.push_back(i);
  }
  // LabelSidecar::read normalizes the gravity vector, which may change its last bit: the whole
  // run wrote it as it had it, so the first shard's numbers are taken as they are written.
  if (merged.gravity) {
    const json first =
        bop::readJsonFile(shards.front().record.file / rel / LabelSidecar::kFileName);
    if (first.contains("gravity") && first["gravity"].is_array() && first["gravity"].size() == 3)
      merged.gravity =
          Eigen::Vector3d(first["gravity"][0].get<double>(), first["gravity"][1].get<double>(),
                          first["gravity"][2].get<double>());
  }
  merged.write(out / rel);
}

void joinModelsInfo(const std::vector<std::pair<std::size_t, fs::path>>& holders,
                    const fs::path& to) {
  std::map<int, json> entries;
  std::map<int, fs::path> from;
  for (const auto& [shard, file] : holders) {
    const json j = bop::readJsonFile(file);
    bop::requireObject(j, file, "models_info");
    for (const auto& [key, value] : j.items()) {
      const int id = bop::idFromKey(key, file);
      const auto [at, fresh] = entries.emplace(id, value);
      if (!fresh && at->second != value)
        throw Error(file, "describes object " + key + " unlike " + from[id].string() +
                              ": the shards are not of one run");
      from.emplace(id, file);
    }
  }
  writeTextAtomically(to, bop::dumpIndex(entries));
}

// BOP's camera.json: the whole run writes its first view's camera (depth scale included) when all
// its views have one size, and none otherwise; each shard knows its own views only. A shard's
// views of a scene are in test/<scene>/ under the BOP root (a scene without views has no folder).
void joinBopCamera(const std::vector<ShardManifest>& shards, const fs::path& rel,
                   const std::vector<std::pair<std::size_t, fs::path>>& holders,
                   const fs::path& to) {
  std::map<std::size_t, json> cameras;  // by shard
  for (const auto& [shard, file] : holders) {
    cameras[shard] = bop::readJsonFile(file);
    bop::requireObject(cameras[shard], file, "camera");
  }
  auto hasViews = [&](std::size_t shard, int scene) {
    char id[16];
    std::snprintf(id, sizeof id, "%06d", scene);
    return fs::exists(shards[shard].record.file / rel.parent_path() / "test" / id /
                      "scene_camera.json");
  };
  for (std::size_t s = 0; s < shards.size(); ++s)
    for (int scene : shards[s].record.shardScenes)
      if (hasViews(s, scene) && !cameras.count(s)) return;  // its views differ in size
  const json& some = cameras.begin()->second;
  for (const auto& [shard, camera] : cameras)
    if (camera.value("width", 0) != some.value("width", 0) ||
        camera.value("height", 0) != some.value("height", 0))
      return;
  for (int scene : shards.front().record.runScenes)
    for (std::size_t s = 0; s < shards.size(); ++s) {
      const auto& own = shards[s].record.shardScenes;
      if (std::find(own.begin(), own.end(), scene) == own.end() || !hasViews(s, scene)) continue;
      if (!cameras.count(s)) return;
      writeTextAtomically(to, cameras[s].dump(2) + "\n");
      return;
    }
  throw Error(holders.front().second, "cannot be joined: no shard holds a test view");
}

}  // namespace

void writeShardManifest(const fs::path& folder, const ShardManifest& m) {
  json same = json::array();
  for (const auto& [what, value] : m.record.sameInEveryShard)
    same.push_back({what, value});
  const json j = {{"format", kFormat},
                  {"version", 1},
                  {"kind", m.kind},
                  {"shard", {{"index", m.record.shard.index}, {"count", m.record.shard.count}}},
                  {"scenes", m.record.shardScenes},
                  {"run_scenes", m.record.runScenes},
                  {"same_in_every_shard", same},
                  {"summary", json::parse(m.summary)}};
  writeTextAtomically(folder / ShardManifest::kFileName, j.dump(1) + "\n");
}

ShardManifest readShardManifest(const fs::path& folder, const std::string& kind) {
  const fs::path file = folder / ShardManifest::kFileName;
  if (!fs::is_directory(folder)) throw Error(folder, "is not a folder (a shard's output folder)");
  if (!fs::exists(file))
    throw Error(folder, "is not a shard's output (it has no " +
                            std::string(ShardManifest::kFileName) + "; " + kind +
                            " --shard K/N writes one)");
  ShardManifest m;
  try {
    std::ifstream in(file);
    const json j = json::parse(in);
    if (j.at("format") != kFormat) throw Error(file, "is not a GT Studio shard manifest");
    m.kind = j.at("kind").get<std::string>();
    if (m.kind != kind) throw Error(folder, "is a shard of " + m.kind + ", not of " + kind);
    m.record.file = folder;
    m.record.shard = {j.at("shard").at("index").get<int>(), j.at("shard").at("count").get<int>()};
    if (m.record.shard.count < 1 || m.record.shard.index < 1 ||
        m.record.shard.index > m.record.shard.count)
      throw Error(file, "names an impossible shard " + toString(m.record.shard));
    m.record.shardScenes = j.at("scenes").get<std::vector<int>>();
    m.record.runScenes = j.at("run_scenes").get<std::vector<int>>();
    for (const json& p : j.at("same_in_every_shard"))
      m.record.sameInEveryShard.emplace_back(p.at(0).get<std::string>(),
                                             p.at(1).get<std::string>());
    m.summary = j.at("summary").dump();
  } catch (const json::exception& e) {
    throw Error(file, std::string("is not a valid shard manifest: ") + e.what());
  }
  return m;
}

std::vector<ShardManifest> readShardSet(const std::vector<fs::path>& folders,
                                        const std::string& kind, const fs::path& out,
                                        std::map<int, int>* owner) {
  std::vector<ShardManifest> manifests;
  std::vector<ShardRecord> records;
  for (const fs::path& folder : folders) {
    manifests.push_back(readShardManifest(folder, kind));
    records.push_back(manifests.back().record);
  }
  const std::map<int, int> owners = checkShardSet(records);
  if (owner) *owner = owners;
  for (const ShardManifest& m : manifests)
    refuseOverlap(m.record.file, out);
  return manifests;
}

FolderMergeCounts mergeShardFolders(const std::vector<ShardManifest>& shards, const fs::path& out,
                                    const std::vector<fs::path>& skip, ProgressSink& progress) {
  progress.report(0.0, "merge: listing the shards' files");
  // Every file and folder of every shard, by its path under the shard's root.
  std::map<fs::path, std::vector<std::pair<std::size_t, fs::path>>> files;
  std::vector<fs::path> folders;
  for (std::size_t s = 0; s < shards.size(); ++s) {
    const fs::path& root = shards[s].record.file;
    for (auto it = fs::recursive_directory_iterator(root); it != fs::recursive_directory_iterator();
         ++it) {
      const fs::path rel = it->path().lexically_relative(root);
      if (it->is_directory())
        folders.push_back(rel);
      else if (rel != ShardManifest::kFileName &&
               std::find(skip.begin(), skip.end(), rel) == skip.end())
        files[rel].emplace_back(s, it->path());
    }
  }
  for (const fs::path& f : folders)
    fs::create_directories(out / f);

  FolderMergeCounts n;
  std::size_t done = 0;
  for (const auto& [rel, holders] : files) {
    if (done++ % 256 == 0) {
      progress.throwIfCancelled();
      progress.report(double(done) / double(files.size()),
                      "merge: file " + std::to_string(done) + "/" + std::to_string(files.size()));
    }
    const fs::path to = out / rel;
    if (rel.filename() == LabelSidecar::kFileName) {
      joinSidecars(shards, rel.parent_path(), out);
      ++n.joined;
    } else if (isModelsInfo(rel)) {
      joinModelsInfo(holders, to);
      ++n.joined;
    } else if (rel.filename() == "camera.json") {
      joinBopCamera(shards, rel, holders, to);
      ++n.joined;
    } else {
      const fs::path& first = holders.front().second;
      for (std::size_t h = 1; h < holders.size(); ++h)
        if (!sameBytes(first, holders[h].second))
          throw Error(holders[h].second, "differs from " + first.string() +
                                             ": the shards are not of one run, or one of them "
                                             "was changed");
      ++(linkOrCopy(first, to) ? n.linked : n.copied);
    }
  }
  progress.report(1.0, "merge: done");
  return n;
}

}  // namespace gts
