// Layout detection and the dispatching openDataset().
#include <gtest/gtest.h>

#include <fstream>

#include "gts/common/error.h"
#include "gts/io/open_dataset.h"
#include "test_bop_data.h"
#include "test_support.h"

namespace fs = std::filesystem;

namespace gts {
namespace {

TEST(OpenDataset, DetectsBop) {
  const fs::path root = test::freshDir("open_bop");
  test::writeBopTestData(test::makeBopTestData(), root);
  std::string why;
  EXPECT_EQ(detectDatasetFormat(root, &why), DatasetFormat::Bop);
  EXPECT_NE(why.find("models_info.json"), std::string::npos) << why;
  const auto ds = openDataset(root);
  EXPECT_EQ(ds->format(), "bop");
  EXPECT_EQ(ds->viewCount(), 2u);
}

TEST(OpenDataset, DetectsBopWithoutModelsFromItsSceneFolders) {
  const fs::path root = test::freshDir("open_bop_scenes");
  test::writeBopTestData(test::makeBopTestData(), root);
  fs::remove_all(root / "models");
  fs::rename(root / "test", root / "test_primesense");
  EXPECT_EQ(detectDatasetFormat(root), DatasetFormat::Bop);
  const auto ds = openDataset(root);
  EXPECT_EQ(ds->viewCount(), 2u);
  bool noted = false;
  for (const auto& n : ds->notes)
    noted = noted || n.find("test_primesense") != std::string::npos;
  EXPECT_TRUE(noted) << "the split folder used is stated in the notes";
}

TEST(OpenDataset, DetectsPcdFolder) {
  std::string why;
  EXPECT_EQ(detectDatasetFormat(test::sharedData("pcl"), &why), DatasetFormat::PcdFolder);
  EXPECT_NE(why.find(".pcd"), std::string::npos) << why;
}

TEST(OpenDataset, DetectsWillow) {
  const fs::path root = test::freshDir("open_willow");
  fs::create_directories(root / "willow_models" / "object_01");
  fs::create_directories(root / "willow_test_set" / "T_01_willow_dataset");
  EXPECT_EQ(detectDatasetFormat(root), DatasetFormat::Willow);
  const fs::path tuw = test::freshDir("open_tuw");
  fs::create_directories(tuw / "models" / "object_01");
  fs::create_directories(tuw / "test_set" / "T_01");
  EXPECT_EQ(detectDatasetFormat(tuw), DatasetFormat::Willow);
}

TEST(OpenDataset, EmptyFolderListsWhatWasLookedFor) {
  const fs::path root = test::freshDir("open_empty");
  std::ofstream(root / "readme.txt") << "not a dataset";
  std::string why;
  EXPECT_FALSE(detectDatasetFormat(root, &why).has_value());
  try {
    openDataset(root);
    FAIL() << "an empty folder is no dataset";
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(root.string()), std::string::npos) << what;
    for (const char* layout : {"Willow", "test_set", "BOP", "models_info.json", "PCD", ".pcd"})
      EXPECT_NE(what.find(layout), std::string::npos) << layout << " missing in: " << what;
  }
}

TEST(OpenDataset, MissingFolderIsAnError) {
  const fs::path missing = test::freshDir("open_missing") / "no_such_folder";
  EXPECT_THROW(detectDatasetFormat(missing), Error);
  try {
    openDataset(missing);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_folder"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace gts
