// TUW writer -> reader round trips, in our spelling of the folders and in the distributed one.
#include <gtest/gtest.h>

#include <fstream>
#include <locale>

#include "gts/io/atomic_file.h"
#include "gts/io/open_dataset.h"
#include "test_support.h"
#include "test_willow_data.h"

namespace fs = std::filesystem;

namespace gts {
namespace {

using test::expectErrorNaming;
using test::poseDistance;

bool anyNoteContains(const Dataset& d, const std::string& text) {
  for (const auto& n : d.notes)
    if (n.find(text) != std::string::npos) return true;
  return false;
}

// Everything the fixture wrote comes back (expectIndicesFromPcd: the distributed variant).
void expectFixture(const Dataset& d, const test::WillowFixture& f) {
  EXPECT_EQ(d.format(), "willow");
  ASSERT_EQ(d.models().size(), 2u);
  EXPECT_EQ(d.models()[0].id, 3);
  EXPECT_EQ(d.models()[0].name, "object_03");
  EXPECT_EQ(d.models()[1].id, 12);
  EXPECT_EQ(d.models()[0].meshFile.filename(), "mesh.ply");
  EXPECT_TRUE(d.models()[1].meshFile.empty());
  EXPECT_EQ(d.models()[0].cloudFile.filename(), "3D_model.pcd");
  ASSERT_TRUE(d.gravity);
  EXPECT_LT((*d.gravity - f.gravity).norm(), 1e-12);

  for (std::size_t i = 0; i < 2; ++i) {
    ASSERT_EQ(d.models()[i].trainingViews.size(), 1u);
    const TrainingViewData t = readWillowTrainingView(d.models()[i].trainingViews[0]);
    EXPECT_EQ(t.objectIndices, f.training[i].objectIndices);
    EXPECT_LT(poseDistance(t.cameraToObject, f.training[i].cameraToObject), 1e-9);
    EXPECT_EQ(cv::norm(t.color, f.training[i].color, cv::NORM_INF), 0.0);
    EXPECT_NEAR(t.intrinsics.fx, 52.5, 1e-3);
  }

  const std::shared_ptr<const Mesh> mesh = d.mesh(3);
  EXPECT_EQ(mesh->vertices.size(), 4u);
  EXPECT_TRUE(mesh->hasUv());
  expectErrorNaming([&] { d.mesh(12); }, "object_12");

  ASSERT_EQ(d.scenes().size(), 2u);
  EXPECT_EQ(d.scenes()[0].id, 1);
  EXPECT_EQ(d.scenes()[0].name, "T_01_willow_dataset");
  EXPECT_EQ(d.scenes()[1].id, 2);
  EXPECT_EQ(d.scenes()[1].name, "T_02_kitchen");
  for (std::size_t s = 0; s < 2; ++s) {
    ASSERT_EQ(d.scenes()[s].views.size(), 2u);
    for (std::size_t v = 0; v < 2; ++v) {
      const View& in = f.views[s][v];
      const ViewInfo& info = d.scenes()[s].views[v];
      EXPECT_EQ(info.id, in.viewId);
      EXPECT_EQ(info.cloud.filename().string().size(), std::string("cloud_0000000007.pcd").size());
      ASSERT_EQ(info.cameraToScene.has_value(), in.cameraToScene.has_value());
      if (in.cameraToScene) {
        EXPECT_LT(poseDistance(*info.cameraToScene, *in.cameraToScene), 1e-9);
      }

      const std::vector<GtInstance> got = d.instances(s, v);
      ASSERT_EQ(got.size(), 3u);
      // Sorted by (object, K): object 3 K 1, object 3 K 2, object 12 K 1.
      const GtInstance* want[] = {&in.instances[0], &in.instances[2], &in.instances[1]};
      for (int i = 0; i < 3; ++i) {
        SCOPED_TRACE(i);
        EXPECT_EQ(got[i].objectId, want[i]->objectId);
        EXPECT_EQ(got[i].instanceIndex, want[i]->instanceIndex);
        EXPECT_LT(poseDistance(got[i].pose, want[i]->pose), 1e-9);
        ASSERT_EQ(got[i].visibleFraction.has_value(), want[i]->visibleFraction.has_value());
        if (want[i]->visibleFraction) {
          EXPECT_NEAR(*got[i].visibleFraction, *want[i]->visibleFraction, 1e-12);
        }
        EXPECT_EQ(got[i].label, want[i]->label);
        EXPECT_EQ(got[i].provenance, want[i]->provenance);
      }

      const std::shared_ptr<const View> view = d.view(s, v);
      EXPECT_EQ(view->sceneId, d.scenes()[s].id);
      EXPECT_EQ(view->viewId, in.viewId);
      EXPECT_EQ(view->instances.size(), 3u);
      EXPECT_EQ(cv::norm(view->color, in.color, cv::NORM_INF), 0.0);
      EXPECT_EQ(cv::norm(view->depth, depthFromCloud(in.cloud), cv::NORM_INF), 0.0);
      EXPECT_NEAR(view->intrinsics.fx, 52.5, 52.5 * 1e-4);
      EXPECT_NEAR(view->intrinsics.cy, 23.5, 1e-2);
      EXPECT_EQ(view->intrinsics.width, 64);
    }
  }
}

TEST(WillowRoundTrip, OurSpelling) {
  const fs::path root = test::freshDir("willow_rt");
  const test::WillowFixture f = test::makeWillowFixture();
  test::writeWillowFixture(f, root);
  EXPECT_TRUE(fs::exists(root / "models/object_03/3D_model.pcd"));
  EXPECT_TRUE(fs::exists(root / "models/object_03/mesh.png"));
  EXPECT_TRUE(fs::exists(root / "models/object_12/views/object_indices_0000.txt"));
  EXPECT_TRUE(fs::exists(root / "models/object_12/views/cloud_0000.png"));
  EXPECT_TRUE(fs::exists(root / "test_set/T_02_kitchen/cloud_0000000007.pcd"));
  EXPECT_TRUE(fs::exists(root / "test_set/T_02_kitchen/pose_0000000007.txt"));
  EXPECT_FALSE(fs::exists(root / "test_set/T_02_kitchen/pose_0000000000.txt"));
  EXPECT_TRUE(
      fs::exists(root / "annotations/T_01_willow_dataset/cloud_0000000000_object_03_2.txt"));
  EXPECT_TRUE(fs::exists(
      root / "annotations/T_01_willow_dataset/cloud_0000000000_occlusion_object_03_2.txt"));
  EXPECT_FALSE(fs::exists(
      root / "annotations/T_01_willow_dataset/cloud_0000000000_occlusion_object_12_1.txt"));
  EXPECT_EQ(
      test::readNumbersForTest(
          root / "annotations/T_01_willow_dataset/cloud_0000000007_occlusion_object_03_1.txt"),
      std::vector<double>{0.5});
  auto d = openWillowDataset(root);
  expectFixture(*d, f);
  EXPECT_TRUE(d->notes.empty() || !anyNoteContains(*d, "distributed"));

  // The generic entry point picks the same reader.
  EXPECT_EQ(openDataset(root)->format(), "willow");
}

// Rewrites a dataset we wrote into the spelling of the distributed copies.
void toDistributedSpelling(const fs::path& root) {
  fs::rename(root / "models", root / "willow_models");
  fs::rename(root / "test_set", root / "willow_test_set");
  fs::create_directories(root / "willow_annotations");
  fs::rename(root / "annotations", root / "willow_annotations" / "willow");
  for (const auto& obj : fs::directory_iterator(root / "willow_models")) {
    const fs::path views = obj.path() / "views";
    const fs::path pose = views / "pose_0000.txt";
    const std::string text = readTextFile(pose);
    std::ofstream(pose) << "42\n" << text;  // the extra leading number
    const fs::path txt = views / "object_indices_0000.txt";
    std::vector<double> idx = test::readNumbersForTest(txt);
    std::ofstream pcd(views / "object_indices_0000.pcd");
    pcd.imbue(std::locale::classic());  // integers without a locale's digit grouping
    pcd << "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS idx\nSIZE 4\nTYPE I\n"
           "COUNT 1\nWIDTH "
        << idx.size() << "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " << idx.size()
        << "\nDATA ascii\n";
    for (double i : idx)
      pcd << int(i) << "\n";
    fs::remove(txt);
  }
}

TEST(WillowRoundTrip, DistributedSpelling) {
  const fs::path root = test::freshDir("willow_dist");
  const test::WillowFixture f = test::makeWillowFixture();
  test::writeWillowFixture(f, root);
  toDistributedSpelling(root);
  auto d = openWillowDataset(root);
  expectFixture(*d, f);
  EXPECT_TRUE(anyNoteContains(*d, "willow_models/")) << ::testing::PrintToString(d->notes);
  EXPECT_TRUE(anyNoteContains(*d, "willow_annotations/willow/"));
  EXPECT_TRUE(anyNoteContains(*d, "17 numbers"));
  EXPECT_TRUE(anyNoteContains(*d, "idx"));
  EXPECT_EQ(openDataset(root)->format(), "willow");
}

TEST(WillowRoundTrip, ChallengeSpellingWithoutSidecar) {
  const fs::path root = test::freshDir("willow_challenge");
  const test::WillowFixture f = test::makeWillowFixture();
  test::writeWillowFixture(f, root);
  fs::rename(root / "models", root / "challenge_models");
  fs::rename(root / "test_set", root / "challenge_test_set");
  fs::create_directories(root / "challenge_annotations");
  fs::rename(root / "annotations", root / "challenge_annotations" / "challenge");
  fs::remove(root / "gtstudio_dataset.json");
  auto d = openWillowDataset(root);
  EXPECT_TRUE(anyNoteContains(*d, "challenge_models/"));
  EXPECT_EQ(d->models().size(), 2u);
  EXPECT_FALSE(d->gravity);
  const auto got = d->instances(0, 0);
  ASSERT_EQ(got.size(), 3u);
  EXPECT_EQ(got[0].label, VisibilityLabel::Unknown);  // no sidecar: nothing invented
  EXPECT_EQ(got[0].provenance, Provenance::Source);
  EXPECT_NEAR(*got[0].visibleFraction, 0.25, 1e-12);
}

TEST(WillowWriter, ViewFromDepthOnlyAndDuplicateK) {
  const fs::path root = test::freshDir("willow_depth");
  auto writer = makeWillowWriter(root);
  const CameraIntrinsics k = test::smallCamera();
  View v;
  v.viewId = 3;
  v.intrinsics = k;
  cv::Mat cloud, color;
  test::makeViewImages(k, 1, cloud, color);
  v.depth = depthFromCloud(cloud);  // no cloud, no colour: as a BOP view may come
  GtInstance a;
  a.objectId = 5;
  a.pose = test::somePose(0.1, 0.2);
  GtInstance b = a;  // same K (0) twice: renumbered 1, 2
  b.pose = test::somePose(0.3, 0.4);
  v.instances = {a, b};
  SceneInfo scene;
  scene.id = 4;
  writer->writeView(scene, v);
  writer->finish();
  auto d = openWillowDataset(root);
  ASSERT_EQ(d->scenes().size(), 1u);
  EXPECT_EQ(d->scenes()[0].name, "T_04");
  const auto view = d->view(0, 0);
  EXPECT_NEAR(view->intrinsics.fx, k.fx, 1e-3 * k.fx);
  EXPECT_LT(cv::norm(view->depth, v.depth, cv::NORM_INF), 1e-6);
  ASSERT_EQ(view->instances.size(), 2u);
  EXPECT_EQ(view->instances[0].instanceIndex, 1);
  EXPECT_EQ(view->instances[1].instanceIndex, 2);
  EXPECT_LT(poseDistance(view->instances[1].pose, b.pose), 1e-9);
  EXPECT_FALSE(view->instances[0].visibleFraction);
}

// A writer never deletes: replacing a folder is convertDataset's job, which builds the new one
// beside it and swaps it in only when complete (test_staged_folder.cpp).
TEST(WillowWriter, RefusesNonEmptyFolderEvenWhenForced) {
  const fs::path root = test::freshDir("willow_force");
  std::ofstream(root / "precious.txt") << "keep me";
  expectErrorNaming([&] { makeWillowWriter(root); }, root.filename().string());
  WriterOptions force;
  force.force = true;
  expectErrorNaming([&] { makeWillowWriter(root, force); }, root.filename().string());
  EXPECT_TRUE(fs::exists(root / "precious.txt"));
}

}  // namespace
}  // namespace gts
