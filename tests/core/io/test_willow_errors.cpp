// Bad TUW input: every problem is a gts::Error naming the file, and opening parses no cloud.
#include <gtest/gtest.h>

#include <fstream>

#include "gts/io/open_dataset.h"
#include "test_support.h"
#include "test_willow_data.h"

namespace fs = std::filesystem;

namespace gts {
namespace {

using test::expectErrorNaming;

class WillowErrors : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = test::freshDir("willow_err");
    test::writeWillowFixture(test::makeWillowFixture(), root_);
  }
  fs::path ann(const std::string& name) const {
    return root_ / "annotations/T_01_willow_dataset" / name;
  }
  fs::path cloud(const std::string& name) const {
    return root_ / "test_set/T_01_willow_dataset" / name;
  }
  fs::path root_;
};

TEST_F(WillowErrors, OpeningReadsNoCloud) {
  std::ofstream(cloud("cloud_0000000000.pcd"), std::ios::trunc) << "garbage, not a PCD\n";
  {
    // Truncate the second cloud to a few bytes of its header.
    std::ofstream(cloud("cloud_0000000007.pcd"), std::ios::trunc) << "# .PCD v0.7\nVERSION";
  }
  std::ofstream(root_ / "models/object_03/3D_model.pcd", std::ios::trunc) << "garbage\n";
  std::ofstream(root_ / "models/object_03/views/cloud_0000.pcd", std::ios::trunc) << "garbage\n";
  std::unique_ptr<Dataset> d;
  ASSERT_NO_THROW(d = openWillowDataset(root_));
  expectErrorNaming([&] { readWillowTrainingView(d->models()[0].trainingViews[0]); },
                    "cloud_0000.pcd");
  ASSERT_EQ(d->scenes()[0].views.size(), 2u);
  expectErrorNaming([&] { d->view(0, 0); }, "cloud_0000000000.pcd");
  expectErrorNaming([&] { d->view(0, 1); }, "cloud_0000000007.pcd");
  EXPECT_EQ(d->instances(0, 0).size(), 3u);  // ground truth does not need the cloud
  EXPECT_NO_THROW(d->view(1, 0));
}

TEST_F(WillowErrors, CloudRemovedAfterOpening) {
  auto d = openWillowDataset(root_);
  fs::remove(cloud("cloud_0000000007.pcd"));
  expectErrorNaming([&] { d->view(0, 1); }, "cloud_0000000007.pcd");
}

TEST_F(WillowErrors, PoseWith15Numbers) {
  const fs::path bad = ann("cloud_0000000000_object_03_2.txt");
  std::ofstream(bad, std::ios::trunc) << "1 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 0\n";
  auto d = openWillowDataset(root_);
  expectErrorNaming([&] { d->instances(0, 0); }, bad.filename().string());
  expectErrorNaming([&] { d->view(0, 0); }, bad.filename().string());
  try {
    d->instances(0, 0);
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("15"), std::string::npos) << e.what();
  }
  EXPECT_EQ(d->instances(0, 1).size(), 3u);  // other views are unaffected
}

TEST_F(WillowErrors, NaNPose) {
  const fs::path bad = ann("cloud_0000000007_object_12_1.txt");
  std::ofstream(bad, std::ios::trunc) << "1 0 0 nan\n0 1 0 0\n0 0 1 0\n0 0 0 1\n";
  auto d = openWillowDataset(root_);
  expectErrorNaming([&] { d->instances(0, 1); }, bad.filename().string());
}

TEST_F(WillowErrors, UnparsablePoseAndOcclusion) {
  const fs::path bad = ann("cloud_0000000000_object_03_1.txt");
  std::ofstream(bad, std::ios::trunc) << "1 0 0 0\n0 one 0 0\n0 0 1 0\n0 0 0 1\n";
  auto d = openWillowDataset(root_);
  expectErrorNaming([&] { d->instances(0, 0); }, bad.filename().string());

  const fs::path occ = ann("cloud_0000000007_occlusion_object_03_1.txt");
  std::ofstream(occ, std::ios::trunc) << "half\n";
  expectErrorNaming([&] { d->instances(0, 1); }, occ.filename().string());
  std::ofstream(occ, std::ios::trunc) << "1.5\n";
  expectErrorNaming([&] { d->instances(0, 1); }, occ.filename().string());
}

TEST_F(WillowErrors, NotRigidPose) {
  const fs::path bad = ann("cloud_0000000000_object_03_1.txt");
  std::ofstream(bad, std::ios::trunc) << "2 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 0 1\n";
  auto d = openWillowDataset(root_);
  expectErrorNaming([&] { d->instances(0, 0); }, bad.filename().string());
}

TEST_F(WillowErrors, BadCameraPoseFailsOpening) {
  // Camera poses are read when the dataset is opened (they are small and part of the index).
  const fs::path bad = root_ / "test_set/T_02_kitchen/pose_0000000007.txt";
  std::ofstream(bad, std::ios::trunc) << "1 0 0\n";
  expectErrorNaming([&] { openWillowDataset(root_); }, bad.filename().string());
}

TEST_F(WillowErrors, BadTrainingViewFiles) {
  auto d = openWillowDataset(root_);
  const TrainingView tv = d->models()[0].trainingViews[0];
  std::ofstream(tv.pose, std::ios::trunc) << "1 2 3 4 5 6 7 8 9 10 11 12 13 14 15\n";
  expectErrorNaming([&] { readWillowTrainingView(tv); }, tv.pose.filename().string());
  std::ofstream(tv.indices, std::ios::trunc) << "1\n2\n999999\n";
  expectErrorNaming([&] { readWillowTrainingView(tv); }, tv.indices.filename().string());
  fs::remove(tv.indices);
  expectErrorNaming([&] { readWillowTrainingView(tv); }, tv.indices.filename().string());
}

TEST_F(WillowErrors, BadSidecarFailsOpening) {
  std::ofstream(root_ / "gtstudio_dataset.json", std::ios::trunc) << "{ not json";
  expectErrorNaming([&] { openWillowDataset(root_); }, "gtstudio_dataset.json");
}

TEST_F(WillowErrors, BadImposterInTheSidecarFailsOpening) {
  const std::string box = R"("bounds_min": [-0.1, -0.1, 0], "bounds_max": [0.1, 0.1, 0.2])";
  const std::string identity = "[1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1]";
  for (const std::string& imposter :
       {R"({"scene": 1, "model_to_scene": [1, 0, 0], )" + box + "}",
        R"({"scene": 1, "model_to_scene": [2,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1], )" + box + "}",
        R"({"scene": 1, "model_to_scene": )" + identity +
            R"(, "bounds_min": [1, 1, 1], "bounds_max": [0, 0, 0]})",
        R"({"model_to_scene": )" + identity + ", " + box + "}"}) {
    std::ofstream(root_ / "gtstudio_dataset.json", std::ios::trunc)
        << R"({"format": "gtstudio-dataset-sidecar", "imposters": [)" << imposter << "]}";
    SCOPED_TRACE(imposter);
    expectErrorNaming([&] { openWillowDataset(root_); }, "gtstudio_dataset.json");
  }
  std::ofstream(root_ / "gtstudio_dataset.json", std::ios::trunc)
      << R"({"imposters": [{"scene": 1, "name": "mug", "model_to_scene": )" << identity << ", "
      << box << "}]}";
  const auto d = openWillowDataset(root_);
  ASSERT_EQ(d->imposters.size(), 1u);
  EXPECT_EQ(d->imposters[0].name, "mug");
  EXPECT_DOUBLE_EQ(d->imposters[0].bounds.max().z(), 0.2);
}

// "unexpected error: stoi" named no file.
TEST_F(WillowErrors, InstanceNumberTooLargeForAnInt) {
  const fs::path file = ann("cloud_0000000000_object_03_12345678901234.txt");
  std::ofstream(file) << "1 0 0 0 0 1 0 0 0 0 1 1 0 0 0 1\n";
  expectErrorNaming([&] { openDataset(root_); }, "cloud_0000000000_object_03_12345678901234.txt");
}

TEST_F(WillowErrors, PoseFarBeyondAnyScene) {
  std::ofstream(ann("cloud_0000000000_object_03_0.txt"))
      << "1 0 0 1e30\n0 1 0 0\n0 0 1 1\n0 0 0 1\n";
  try {
    openDataset(root_)->instances(0, 0);  // poses may be read at opening or with the view
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("cloud_0000000000_object_03_0.txt"), std::string::npos) << what;
    EXPECT_NE(what.find("translation of the pose"), std::string::npos) << what;
  }
}

TEST(WillowOpen, NotADataset) {
  const fs::path empty = test::freshDir("willow_empty");
  expectErrorNaming([&] { openWillowDataset(empty); }, empty.filename().string());
  expectErrorNaming([&] { openWillowDataset(empty / "nothing_here"); }, "nothing_here");
}

TEST(WillowOpen, TestSetOnlyHasNoteAndNoGroundTruth) {
  const fs::path root = test::freshDir("willow_testonly");
  test::writeWillowFixture(test::makeWillowFixture(), root);
  fs::remove_all(root / "models");
  fs::remove_all(root / "annotations");
  auto d = openWillowDataset(root);
  EXPECT_TRUE(d->models().empty());
  EXPECT_TRUE(d->instances(0, 0).empty());
  EXPECT_GE(d->notes.size(), 2u);
}

}  // namespace
}  // namespace gts
