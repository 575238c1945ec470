// A folder of PCD files as one scene: the real PCL clouds of ../shared/data/pcl.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <opencv2/core.hpp>

#include "gts/common/error.h"
#include "gts/io/mesh_io.h"
#include "gts/io/open_dataset.h"
#include "gts/io/pcd_io.h"
#include "test_support.h"

namespace fs = std::filesystem;

namespace gts {
namespace {

bool anyNoteContains(const Dataset& d, const std::string& text) {
  for (const auto& n : d.notes)
    if (n.find(text) != std::string::npos) return true;
  return false;
}

TEST(PcdFolder, SharedPclCloudsAreOneSceneOfOrganizedViews) {
  const fs::path root = test::sharedData("pcl");
  auto d = openPcdFolder(root);
  EXPECT_EQ(d->format(), "pcd");
  EXPECT_TRUE(d->models().empty());
  ASSERT_EQ(d->scenes().size(), 1u);
  const SceneInfo& scene = d->scenes()[0];
  // milk.pcd and milk_color.pcd are crops (height 1): skipped, each with a note.
  ASSERT_EQ(scene.views.size(), 2u);
  EXPECT_EQ(scene.views[0].cloud.filename(), "milk_cartoon_all_small_clorox.pcd");
  EXPECT_EQ(scene.views[1].cloud.filename(), "table_scene_mug_stereo_textured.pcd");
  EXPECT_EQ(scene.views[0].id, 0);
  EXPECT_EQ(scene.views[1].id, 1);
  EXPECT_TRUE(anyNoteContains(*d, "milk.pcd")) << ::testing::PrintToString(d->notes);
  EXPECT_TRUE(anyNoteContains(*d, "milk_color.pcd"));
  EXPECT_TRUE(anyNoteContains(*d, "not an organized cloud"));

  const auto kinect = d->view(0, 0);
  EXPECT_NEAR(kinect->intrinsics.fx, 525.0, 0.525);
  EXPECT_NEAR(kinect->intrinsics.fy, 525.0, 0.525);
  EXPECT_NEAR(kinect->intrinsics.cx, 319.5, 0.3195);
  EXPECT_NEAR(kinect->intrinsics.cy, 239.5, 0.2395);
  EXPECT_EQ(kinect->color.size(), cv::Size(640, 480));
  EXPECT_EQ(kinect->depth.type(), CV_32F);
  EXPECT_TRUE(kinect->instances.empty());
  EXPECT_GT(cv::countNonZero(kinect->depth), 100000);

  const auto stereo = d->view(0, 1);
  EXPECT_NEAR(stereo->intrinsics.fx, 964.36, 0.96436);
  EXPECT_NEAR(stereo->intrinsics.fy, 964.36, 0.96436);
  EXPECT_THROW(d->mesh(1), Error);
  EXPECT_EQ(openDataset(root)->format(), "pcd");
}

TEST(PcdFolder, NoOrganizedCloudIsAnError) {
  const fs::path dir = test::freshDir("pcdfolder_none");
  OrganizedCloud list;
  list.xyz = cv::Mat(10, 1, CV_32FC3, cv::Scalar(0, 0, 1));
  writePcd(dir / "points.pcd", list);
  try {
    openPcdFolder(dir);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(dir.filename().string()), std::string::npos) << e.what();
  }
}

TEST(PcdFolder, GarbageFileIsSkippedWithNoteAndBadCloudFailsOnLoad) {
  const fs::path dir = test::freshDir("pcdfolder_garbage");
  fs::copy_file(test::sharedData("pcl/milk_cartoon_all_small_clorox.pcd"), dir / "a.pcd");
  std::ofstream(dir / "b.pcd") << "not a cloud\n";
  auto d = openPcdFolder(dir);
  ASSERT_EQ(d->scenes()[0].views.size(), 1u);
  EXPECT_TRUE(anyNoteContains(*d, "b.pcd"));
  // A valid header with a truncated body is listed, and fails only when loaded.
  std::string bytes;
  {
    std::ifstream in(dir / "a.pcd", std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  std::ofstream(dir / "c.pcd", std::ios::binary) << bytes.substr(0, bytes.size() / 3);
  d = openPcdFolder(dir);
  ASSERT_EQ(d->scenes()[0].views.size(), 2u);
  try {
    d->view(0, 1);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("c.pcd"), std::string::npos) << e.what();
  }
}

// A tetrahedron `size` metres across.
Mesh tetrahedron(float size) {
  Mesh m;
  m.vertices = {{0, 0, 0}, {size, 0, 0}, {0, size, 0}, {0, 0, size}};
  m.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  return m;
}

TEST(PcdFolder, AttachedModelsAreItsObjectsInFileNameOrder) {
  // The real Kinect clouds, annotated from scratch: a folder of meshes becomes the dataset's
  // objects, so instances can be added and exported.
  const fs::path models = test::freshDir("attached_models");
  writePly(models / "b_mug.ply", tetrahedron(0.1f));
  writePly(models / "a_box.ply", tetrahedron(0.2f));
  std::ofstream(models / "readme.txt") << "not a mesh\n";
  const auto d = openDatasetWithModels(test::sharedData("pcl"), models);
  EXPECT_EQ(d->format(), "pcd");
  ASSERT_EQ(d->models().size(), 2u);
  EXPECT_EQ(d->models()[0].id, 1);
  EXPECT_EQ(d->models()[0].name, "a_box");
  EXPECT_EQ(d->models()[1].id, 2);
  EXPECT_EQ(d->models()[1].name, "b_mug");
  EXPECT_NEAR(d->models()[0].diameter, 0.2 * std::sqrt(2.0), 1e-6);
  EXPECT_EQ(d->mesh(2)->triangles.size(), 4u);
  ASSERT_EQ(d->scenes().size(), 1u);
  EXPECT_EQ(d->scenes()[0].views.size(), 2u);
  EXPECT_TRUE(anyNoteContains(*d, "Models attached from"));
  // Opened without the folder, it has no objects again.
  const auto plain = openPcdFolder(test::sharedData("pcl"));
  EXPECT_TRUE(plain->models().empty());
}

TEST(PcdFolder, AttachingModelsRefusesWhatItCannotUseNamingIt) {
  const fs::path empty = test::freshDir("attached_none");
  try {
    openDatasetWithModels(test::sharedData("pcl"), empty);
    FAIL() << "an empty models folder was attached";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("holds no mesh"), std::string::npos) << e.what();
  }
  const fs::path bad = test::freshDir("attached_bad");
  std::ofstream(bad / "broken.ply") << "ply\nformat ascii 1.0\nelement vertex 3\nend_header\n1 2\n";
  try {
    openDatasetWithModels(test::sharedData("pcl"), bad);
    FAIL() << "a broken mesh was attached";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("broken.ply"), std::string::npos) << e.what();
  }
  try {
    openDatasetWithModels(test::sharedData("pcl"), bad / "missing");
    FAIL() << "a missing folder was attached";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("missing"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace gts
