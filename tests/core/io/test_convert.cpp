// convertDataset: BOP -> Willow -> BOP keeps poses and labels; progress, cancel, and the refusal
// to write into (or over) the source.
#include <gtest/gtest.h>

#include <map>
#include <tuple>

#include "gts/common/error.h"
#include "gts/io/convert.h"
#include "gts/io/open_dataset.h"
#include "test_bop_data.h"
#include "test_support.h"

namespace fs = std::filesystem;

namespace gts {
namespace {

class RecordingProgress : public ProgressSink {
 public:
  void report(double fraction, const std::string& stage) override {
    fractions.push_back(fraction);
    stages.push_back(stage);
  }
  bool cancelled() const override {
    return cancelAfter >= 0 && int(fractions.size()) >= cancelAfter;
  }
  std::vector<double> fractions;
  std::vector<std::string> stages;
  int cancelAfter = -1;
};

using InstanceKey = std::tuple<int, int, int, int>;  // scene, view, object, K
std::map<InstanceKey, GtInstance> instancesOf(const Dataset& ds) {
  std::map<InstanceKey, GtInstance> out;
  for (std::size_t s = 0; s < ds.scenes().size(); ++s)
    for (std::size_t v = 0; v < ds.scenes()[s].views.size(); ++v)
      for (const GtInstance& i : ds.instances(s, v))
        out[{ds.scenes()[s].id, ds.scenes()[s].views[v].id, i.objectId, i.instanceIndex}] = i;
  return out;
}

fs::path writeSource(const std::string& name) {
  const fs::path root = test::freshDir(name);
  test::writeBopTestData(test::makeBopTestData(), root);
  return root;
}

TEST(Convert, BopToWillowToBopKeepsPosesAndLabels) {
  const auto source = openBopDataset(writeSource("convert_src"));
  const fs::path willow = test::freshDir("convert_willow") / "out";
  const fs::path back = test::freshDir("convert_back") / "out";
  NullProgress quiet;
  convertDataset(*source, DatasetFormat::Willow, willow, {}, quiet);
  const auto mid = openWillowDataset(willow);
  EXPECT_EQ(mid->viewCount(), source->viewCount());
  convertDataset(*mid, DatasetFormat::Bop, back, {}, quiet);
  const auto result = openBopDataset(back);

  const auto want = instancesOf(*source), got = instancesOf(*result);
  ASSERT_EQ(got.size(), want.size());
  for (const auto& [key, w] : want) {
    auto it = got.find(key);
    ASSERT_NE(it, got.end()) << "instance lost: object " << std::get<2>(key);
    const GtInstance& g = it->second;
    EXPECT_LT((g.pose.translation() - w.pose.translation()).norm(), 1e-6);
    EXPECT_LT((g.pose.linear() - w.pose.linear()).cwiseAbs().maxCoeff(), 1e-6);
    EXPECT_EQ(g.label, w.label);
    EXPECT_EQ(g.provenance, w.provenance);
  }
  ASSERT_TRUE(result->gravity.has_value());
  EXPECT_LT((*result->gravity - *source->gravity).norm(), 1e-9);
}

TEST(Convert, BopToBopKeepsEverythingAndReportsProgress) {
  const auto source = openBopDataset(writeSource("convert_bop_src"));
  const fs::path out = test::freshDir("convert_bop_out") / "copy";
  RecordingProgress progress;
  convertDataset(*source, DatasetFormat::Bop, out, {}, progress);
  const auto copy = openBopDataset(out);
  ASSERT_EQ(copy->viewCount(), 2u);
  EXPECT_EQ(copy->models()[0].name, "cereal_box");
  const auto want = instancesOf(*source), got = instancesOf(*copy);
  ASSERT_EQ(got.size(), want.size());
  for (const auto& [key, w] : want) {
    const GtInstance& g = got.at(key);
    EXPECT_LT((g.pose.translation() - w.pose.translation()).norm(), 1e-9);
    EXPECT_EQ(g.label, w.label);
    EXPECT_EQ(g.visibleFraction, w.visibleFraction);
    EXPECT_EQ(g.stats.has_value(), w.stats.has_value());
  }
  EXPECT_EQ(copy->view(0, 1)->masks.size(), 3u);

  ASSERT_FALSE(progress.fractions.empty());
  for (std::size_t i = 1; i < progress.fractions.size(); ++i)
    EXPECT_GE(progress.fractions[i], progress.fractions[i - 1]);
  EXPECT_EQ(progress.fractions.back(), 1.0);
  bool viewStage = false;
  for (const auto& s : progress.stages)
    viewStage = viewStage || s == "view 2/2 of scene 000003";
  EXPECT_TRUE(viewStage);
}

TEST(Convert, CancelStopsBeforeTheIndexFiles) {
  const auto source = openBopDataset(writeSource("convert_cancel_src"));
  const fs::path out = test::freshDir("convert_cancel_out") / "copy";
  RecordingProgress progress;
  progress.cancelAfter = 3;
  EXPECT_THROW(convertDataset(*source, DatasetFormat::Bop, out, {}, progress), Cancelled);
  EXPECT_FALSE(fs::exists(out / "test" / "000003" / "scene_gt.json"));
}

TEST(Convert, RefusesToWriteIntoOrOverTheSource) {
  // The source sits one level down, so that a failing check could only harm this test's folder.
  const fs::path src = test::freshDir("convert_refuse") / "parent" / "src";
  test::writeBopTestData(test::makeBopTestData(), src);
  const auto source = openBopDataset(src);
  NullProgress quiet;
  for (const fs::path& out : {src, src / "converted", src.parent_path()}) {
    try {
      convertDataset(*source, DatasetFormat::Bop, out, {true}, quiet);
      FAIL() << "wrote to " << out;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("source"), std::string::npos) << e.what();
    }
  }
  EXPECT_FALSE(fs::exists(src / "converted"));
  EXPECT_EQ(openBopDataset(src)->viewCount(), 2u);  // untouched
}

}  // namespace
}  // namespace gts
