// Sharded generation: the shards of a dataset (SynthOptions::shard) merge into the very files one
// run writes, in both layouts; a cancelled merge leaves no output and an old one as it was.
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <sstream>

#include "gts/common/error.h"
#include "gts/io/shard_folder.h"
#include "gts/synth/synth_shards.h"
#include "test_support.h"

namespace fs = std::filesystem;

namespace gts {
namespace {

std::map<fs::path, std::string> tree(const fs::path& root) {
  std::map<fs::path, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(root))
    if (e.is_regular_file()) {
      std::ifstream in(e.path(), std::ios::binary);
      std::ostringstream s;
      s << in.rdbuf();
      files[e.path().lexically_relative(root)] = s.str();
    }
  return files;
}

SynthOptions tiny(DatasetFormat format) {
  SynthOptions o = SynthOptions::small();
  o.objects = 3;
  o.scenes = 3;
  o.viewsPerScene = 1;
  o.trainingViews = 2;
  o.trainWidth = 64;
  o.trainHeight = 48;
  o.format = format;
  return o;
}

class CancelAtOnce : public ProgressSink {
 public:
  void report(double, const std::string&) override {}
  bool cancelled() const override { return true; }
};

TEST(SynthShards, MergeIntoTheFilesOneRunWrites) {
  for (DatasetFormat format : {DatasetFormat::Willow, DatasetFormat::Bop}) {
    const fs::path dir = test::freshDir(std::string("synth_shards_") + toString(format));
    NullProgress quiet;
    const SynthSummary whole = synthesizeDataset(tiny(format), dir / "whole", quiet);
    std::vector<fs::path> parts;
    for (int k = 1; k <= 2; ++k) {
      SynthOptions o = tiny(format);
      o.shard = {k, 2};
      parts.push_back(dir / ("part" + std::to_string(k)));
      synthesizeDataset(o, parts.back(), quiet);
      EXPECT_TRUE(fs::exists(parts.back() / ShardManifest::kFileName));
    }
    const SynthSummary merged = mergeSynthShards(parts, dir / "merged", false, quiet);
    EXPECT_EQ(merged.objects, whole.objects);
    EXPECT_EQ(merged.views, whole.views);
    EXPECT_EQ(merged.instances, whole.instances);
    EXPECT_EQ(merged.fullyOccluded, whole.fullyOccluded);
    const auto a = tree(dir / "whole"), b = tree(dir / "merged");
    ASSERT_EQ(a.size(), b.size()) << toString(format);
    for (const auto& [rel, bytes] : a) {
      ASSERT_TRUE(b.count(rel)) << rel;
      EXPECT_EQ(b.at(rel), bytes) << rel << " differs";
    }

    // Cancelled: no output; with --force, the old output stays until a merge completes.
    CancelAtOnce cancel;
    EXPECT_THROW(mergeSynthShards(parts, dir / "never", false, cancel), Cancelled);
    EXPECT_FALSE(fs::exists(dir / "never"));
    EXPECT_THROW(mergeSynthShards(parts, dir / "merged", true, cancel), Cancelled);
    EXPECT_EQ(tree(dir / "merged"), b);
    EXPECT_THROW(mergeSynthShards(parts, dir / "merged", false, quiet), Error);
  }
}

}  // namespace
}  // namespace gts
