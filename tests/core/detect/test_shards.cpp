// Sharded runs: K/N is read strictly, every scene lands in exactly one shard, and the shards of a
// detection run merge into the very files the whole run writes; shards of another run, a shard
// given twice, a missing one and one holding another's scene are refused by name.
#include <gtest/gtest.h>

#include <fstream>
#include <set>
#include <sstream>

#include "detect_data.h"
#include "gts/common/error.h"
#include "gts/dataset/shard.h"
#include "gts/detect/breakdown.h"
#include "gts/detect/params.h"
#include "gts/detect/run.h"

namespace gts::detect {
namespace {

std::string contents(const std::filesystem::path& f) {
  std::ifstream in(f, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void expectRefused(const std::function<void()>& f, const std::string& text) {
  try {
    f();
    ADD_FAILURE() << "not refused; expected \"" << text << "\"";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
  }
}

TEST(Shard, KOfNIsReadStrictly) {
  const Shard s = parseShard("2/8");
  EXPECT_EQ(s.index, 2);
  EXPECT_EQ(s.count, 8);
  EXPECT_EQ(toString(s), "2/8");
  EXPECT_TRUE(parseShard("1/1").whole());
  for (const char* bad : {"0/3", "4/3", "a/b", "3", "1/0", "", "/2", "1/", "-1/2", "1/2/3"})
    expectRefused([&] { parseShard(bad); }, "--shard");
}

TEST(Shard, EverySceneIsInExactlyOneShard) {
  const std::vector<int> scenes = {4, 9, 1, 7, 3, 12, 5};
  for (int n = 1; n <= 9; ++n) {
    std::multiset<int> all;
    for (int k = 1; k <= n; ++k)
      for (int id : shardScenes(scenes, {k, n}))
        all.insert(id);
    EXPECT_EQ(all, std::multiset<int>(scenes.begin(), scenes.end())) << n << " shards";
  }
  EXPECT_EQ(shardScenes(scenes, {2, 3}), (std::vector<int>{9, 3}));
}

TEST(DetectionRun, ShardsMergeIntoTheFilesTheWholeRunWrites) {
  const auto d = openDataset(test::smallDetectDataset());
  const Detector detector(test::smallDetectModels());
  DetectionRun whole;
  whole.models = "models";
  whole.dataset = test::smallDetectDataset().string();
  whole.paramsJson = detectorParamsJson(detector.params());
  std::vector<ViewIndex> views;
  for (std::size_t v = 0; v < d->scenes()[0].views.size() && v < 3; ++v)
    views.push_back({0, v});
  NullProgress progress;
  detectViews(*d, detector, views, progress,
              [&](const ViewIndex&, int scene, int view, ViewDetections&& v) {
                whole.views[{scene, view}] = std::make_shared<const ViewDetections>(std::move(v));
              });
  // Three scenes (the small dataset has one: its views stand in for the others' too), so that
  // two shards of 2 and 1 scenes are merged.
  const int scene = d->scenes()[0].id;
  whole.runSceneIds = {scene, scene + 100, scene + 200};
  for (const auto& [key, v] : std::map(whole.views))
    for (int offset : {100, 200})
      whole.views[{key.first + offset, key.second}] = v;
  const auto dir = test::freshDir("shards");
  writeDetectionRun(dir / "whole.csv", whole);

  const int n = 2;
  std::vector<std::pair<std::filesystem::path, DetectionRun>> shards;
  for (int k = n; k >= 1; --k) {  // in any order
    DetectionRun s = whole;
    s.shard = {k, n};
    s.shardSceneIds = shardScenes(whole.runSceneIds, s.shard);
    s.views.clear();
    for (const auto& [key, v] : whole.views)
      if (std::count(s.shardSceneIds.begin(), s.shardSceneIds.end(), key.first)) s.views[key] = v;
    const auto file = dir / ("shard" + std::to_string(k) + ".csv");
    writeDetectionRun(file, s);
    shards.emplace_back(file, readDetectionBreakdown(breakdownFileOf(file)));
    EXPECT_EQ(shards.back().second.shard.index, k);
    EXPECT_EQ(shards.back().second.shardSceneIds, s.shardSceneIds);
  }
  const DetectionRun merged = mergeDetectionShards(shards);
  EXPECT_TRUE(merged.shard.whole());
  writeDetectionRun(dir / "merged.csv", merged);
  EXPECT_EQ(contents(dir / "merged.csv"), contents(dir / "whole.csv"));
  EXPECT_EQ(contents(dir / "merged.json"), contents(dir / "whole.json"));

  // What is refused, by name.
  expectRefused([&] { mergeDetectionShards({shards[0]}); }, "shard 1/2 is missing");
  expectRefused([&] { mergeDetectionShards({shards[0], shards[0]}); }, "again");
  auto other = shards;
  other[1].second.paramsJson = "{}";
  expectRefused([&] { mergeDetectionShards(other); }, "detector parameters differ");
  other = shards;
  other[1].second.shard.count = 3;
  expectRefused([&] { mergeDetectionShards(other); }, "shard counts differ");
  other = shards;
  auto stray = other[1].second.views.begin();
  const DetectionRun::ViewKey foreign{shards[0].second.shardSceneIds.front(), 999};
  other[1].second.views[foreign] = stray->second;
  expectRefused([&] { mergeDetectionShards(other); }, "which is not in shard");
  expectRefused([&] { mergeDetectionShards({{dir / "whole.csv", whole}}); }, "is not a shard");
}

}  // namespace
}  // namespace gts::detect
