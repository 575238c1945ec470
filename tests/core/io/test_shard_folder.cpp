// Shard folders: the set of shards is checked by name (missing, twice, another run's, wrong
// scenes), manifests round-trip, and the folder merge takes files as they are, refuses shards
// that disagree on a file, and joins the index files each shard holds a part of: the label
// sidecar (labels; imposters alike in every shard kept, else in the run's scene order) and BOP's
// models_info.json.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "gts/common/error.h"
#include "gts/io/label_sidecar.h"
#include "gts/io/shard_folder.h"
#include "test_support.h"

namespace fs = std::filesystem;

namespace gts {
namespace {

std::string contents(const fs::path& f) {
  std::ifstream in(f, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void write(const fs::path& f, const std::string& text) {
  fs::create_directories(f.parent_path());
  std::ofstream(f, std::ios::binary) << text;
}

std::string refusal(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "not refused";
}

ShardRecord record(int k, int n, const std::vector<int>& run, const std::string& settings = "a") {
  return {
      "shard" + std::to_string(k), {k, n}, run, shardScenes(run, {k, n}), {{"settings", settings}}};
}

TEST(ShardSet, EveryShardOnceOfOneRun) {
  const std::vector<int> run = {3, 5, 8, 9, 11};
  const std::map<int, int> owner = checkShardSet({record(2, 2, run), record(1, 2, run)});
  EXPECT_EQ(owner, (std::map<int, int>{{3, 1}, {5, 2}, {8, 1}, {9, 2}, {11, 1}}));
  EXPECT_NE(refusal([&] {
              checkShardSet({record(1, 3, run), record(3, 3, run)});
            }).find("shard 2/3 is missing"),
            std::string::npos);
  EXPECT_NE(refusal([&] {
              checkShardSet({record(1, 2, run), record(1, 2, run)});
            }).find("is shard 1/2 again"),
            std::string::npos);
  EXPECT_NE(refusal([&] {
              checkShardSet({record(1, 2, run), record(2, 2, run, "b")});
            }).find("shard2: is not a shard of the same run as shard1 (settings differ)"),
            std::string::npos);
  EXPECT_NE(refusal([&] {
              checkShardSet({record(1, 2, run), record(2, 3, run)});
            }).find("shard counts differ"),
            std::string::npos);
  EXPECT_NE(refusal([&] {
              checkShardSet({record(1, 2, run), record(2, 2, {3, 5, 8})});
            }).find("the run's scenes differ"),
            std::string::npos);
  ShardRecord wrong = record(2, 2, run);
  wrong.shardScenes = {5};
  EXPECT_NE(refusal([&] {
              checkShardSet({record(1, 2, run), wrong});
            }).find("lists scenes that are not those of shard 2/2"),
            std::string::npos);
  EXPECT_NE(refusal([&] { checkShardSet({record(1, 1, run)}); }).find("is not a shard"),
            std::string::npos);
}

ShardManifest makeShard(const fs::path& dir, int k, int n, const std::vector<int>& run) {
  ShardManifest m;
  m.kind = "test";
  m.record = record(k, n, run);
  m.record.file = dir;
  m.summary = R"({"views": 2})";
  fs::create_directories(dir);
  writeShardManifest(dir, m);
  return readShardManifest(dir, "test");
}

ImposterPlacement imposter(int scene, const std::string& name) {
  ImposterPlacement p;
  p.sceneId = scene;
  p.name = name;
  p.modelToScene.translation() = Eigen::Vector3d(0.1 * scene, 0.2, 0.3);
  p.bounds =
      Eigen::AlignedBox3d(Eigen::Vector3d(-0.05, -0.05, 0), Eigen::Vector3d(0.05, 0.05, 0.1));
  return p;
}

TEST(ShardFolder, ManifestRoundTripsAndNamesItsKind) {
  const fs::path dir = test::freshDir("shard_manifest");
  const ShardManifest m = makeShard(dir / "a", 2, 3, {1, 2, 3, 4});
  EXPECT_EQ(m.record.shard.index, 2);
  EXPECT_EQ(m.record.shardScenes, (std::vector<int>{2}));
  EXPECT_EQ(m.record.runScenes, (std::vector<int>{1, 2, 3, 4}));
  EXPECT_EQ(m.record.sameInEveryShard, record(2, 3, {1, 2, 3, 4}).sameInEveryShard);
  EXPECT_EQ(m.summary, R"({"views":2})");
  EXPECT_NE(refusal([&] {
              readShardManifest(dir / "a", "synth");
            }).find("is a shard of test, not of synth"),
            std::string::npos);
  fs::create_directories(dir / "plain");
  EXPECT_NE(
      refusal([&] { readShardManifest(dir / "plain", "synth"); }).find("is not a shard's output"),
      std::string::npos);
  write(dir / "bad" / ShardManifest::kFileName, "{\"format\": \"gtstudio-shard\"");
  EXPECT_NE(
      refusal([&] { readShardManifest(dir / "bad", "synth"); }).find("not a valid shard manifest"),
      std::string::npos);
}

TEST(ShardFolder, MergeTakesFilesAsTheyAreAndJoinsTheIndexFiles) {
  const fs::path dir = test::freshDir("shard_merge");
  const std::vector<int> run = {1, 2, 3};
  std::vector<ShardManifest> shards = {makeShard(dir / "s1", 1, 2, run),
                                       makeShard(dir / "s2", 2, 2, run)};
  // Each shard's own scenes, a file both hold alike, BOP's models_info with each one's objects.
  write(dir / "s1/test/000001/scene_gt.json", "one");
  write(dir / "s1/test/000003/scene_gt.json", "three");
  write(dir / "s2/test/000002/scene_gt.json", "two");
  write(dir / "s1/models/obj_000001.ply", "mesh");
  write(dir / "s2/models/obj_000001.ply", "mesh");
  write(dir / "s1/models/models_info.json", "{\n  \"1\": {\"diameter\":10.0}\n}\n");
  write(dir / "s2/models/models_info.json", "{\n  \"2\": {\"diameter\":20.5}\n}\n");
  fs::create_directories(dir / "s2/empty");
  // Labels of each shard's scenes; the imposters of each shard's scenes only.
  LabelSidecar a, b;
  // A measured gravity, not an axis: reading normalizes it again, which may change its last bit,
  // so the merge must keep the numbers as the shards wrote them.
  a.gravity = b.gravity = Eigen::Vector3d(0.0123, -0.2471, -0.9689).normalized();
  a.labels[{1, 0, 4, 0}] = {VisibilityLabel::Partial, Provenance::Auto};
  a.labels[{3, 0, 4, 0}] = {VisibilityLabel::Visible, Provenance::Source};
  b.labels[{2, 1, 5, 0}] = {VisibilityLabel::FullyOccluded, Provenance::Manual};
  a.imposters = {imposter(1, "mug"), imposter(3, "can")};
  b.imposters = {imposter(2, "box")};
  a.write(dir / "s1");
  b.write(dir / "s2");

  const fs::path out = dir / "out";
  fs::create_directories(out);
  NullProgress quiet;
  const FolderMergeCounts n = mergeShardFolders(shards, out, {}, quiet);
  EXPECT_EQ(n.joined, 2u);
  EXPECT_EQ(n.linked + n.copied, 4u);
  EXPECT_EQ(contents(out / "test/000002/scene_gt.json"), "two");
  EXPECT_EQ(contents(out / "models/obj_000001.ply"), "mesh");
  EXPECT_TRUE(fs::is_directory(out / "empty"));
  EXPECT_FALSE(fs::exists(out / ShardManifest::kFileName));
  EXPECT_EQ(contents(out / "models/models_info.json"),
            "{\n  \"1\": {\"diameter\":10.0},\n  \"2\": {\"diameter\":20.5}\n}\n");

  // The joined sidecar is the one a whole run writes: every label, imposters by scene.
  LabelSidecar whole;
  whole.gravity = a.gravity;
  whole.labels = a.labels;
  whole.labels.insert(b.labels.begin(), b.labels.end());
  whole.imposters = {imposter(1, "mug"), imposter(2, "box"), imposter(3, "can")};
  whole.write(dir / "whole");
  EXPECT_EQ(contents(out / LabelSidecar::kFileName),
            contents(dir / "whole" / LabelSidecar::kFileName));

  // Imposters alike in every shard (an export's: the whole dataset's) are kept as they are.
  a.imposters = b.imposters = {imposter(3, "can"), imposter(1, "mug")};
  a.write(dir / "s1");
  b.write(dir / "s2");
  fs::remove_all(out);
  fs::create_directories(out);
  mergeShardFolders(shards, out, {}, quiet);
  EXPECT_EQ(LabelSidecar::read(out).imposters.front().name, "can");

  // Shards that disagree on a file, or on an object, are not one run's.
  write(dir / "s2/models/obj_000001.ply", "another mesh");
  fs::remove_all(out);
  fs::create_directories(out);
  EXPECT_NE(refusal([&] {
              mergeShardFolders(shards, out, {}, quiet);
            }).find("obj_000001.ply: differs from"),
            std::string::npos);
  write(dir / "s2/models/obj_000001.ply", "mesh");
  write(dir / "s2/models/models_info.json", "{\n  \"1\": {\"diameter\":11.0}\n}\n");
  EXPECT_NE(
      refusal([&] { mergeShardFolders(shards, out, {}, quiet); }).find("describes object 1 unlike"),
      std::string::npos);
  write(dir / "s2/models/models_info.json", "{\n  \"2\": {\"diameter\":20.5}\n}\n");
  b.labels[{1, 0, 4, 0}] = {VisibilityLabel::Visible, Provenance::Auto};
  b.write(dir / "s2");
  EXPECT_NE(refusal([&] {
              mergeShardFolders(shards, out, {}, quiet);
            }).find("labels an instance of scene 1"),
            std::string::npos);
}

}  // namespace
}  // namespace gts
