// BOP writer -> reader round trip: everything written comes back in metres, exactly where the
// format is exact and within the depth quantization where it is not.
#include <gtest/gtest.h>

#include <fstream>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "gts/common/error.h"
#include "gts/io/atomic_file.h"
#include "gts/io/bop_format.h"
#include "gts/io/convert.h"
#include "gts/io/open_dataset.h"
#include "gts/io/pcd_io.h"
#include "gts/io/training_view.h"
#include "test_bop_data.h"
#include "test_support.h"
#include "test_willow_data.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace gts {
namespace {

bool sameImage(const cv::Mat& a, const cv::Mat& b) {
  if (a.size() != b.size() || a.type() != b.type()) return false;
  cv::Mat diff;
  cv::absdiff(a, b, diff);
  return cv::countNonZero(diff.reshape(1)) == 0;
}

void expectPoseNear(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  EXPECT_LT((a.translation() - b.translation()).norm(), 1e-6);
  EXPECT_LT((a.linear() - b.linear()).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(BopRoundTrip, WriteThenReadKeepsEverything) {
  const auto d = test::makeBopTestData();
  const fs::path root = test::freshDir("bop_roundtrip");
  test::writeBopTestData(d, root);

  const auto ds = openBopDataset(root);
  EXPECT_EQ(ds->format(), "bop");
  ASSERT_EQ(ds->models().size(), 2u);
  EXPECT_EQ(ds->models()[0].name, "cereal_box");
  EXPECT_EQ(ds->models()[1].name, "obj_000002");
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_NEAR(ds->models()[i].diameter, d.meshes[i].diameter(), 1e-6);
    const auto mesh = ds->mesh(d.models[i].id);
    ASSERT_EQ(mesh->vertices.size(), d.meshes[i].vertices.size());
    ASSERT_EQ(mesh->triangles.size(), d.meshes[i].triangles.size());
    for (std::size_t j = 0; j < mesh->vertices.size(); ++j)
      EXPECT_LT((mesh->vertices[j] - d.meshes[i].vertices[j]).norm(), 1e-6);
  }
  ASSERT_TRUE(ds->gravity.has_value());
  EXPECT_LT((*ds->gravity - Eigen::Vector3d(0, 0.6, 0.8)).norm(), 1e-12);

  ASSERT_EQ(ds->scenes().size(), 1u);
  EXPECT_EQ(ds->scenes()[0].id, 3);
  ASSERT_EQ(ds->scenes()[0].views.size(), 2u);
  for (std::size_t vi = 0; vi < 2; ++vi) {
    const View& want = d.views[vi];
    const auto got = ds->view(0, vi);
    EXPECT_EQ(got->sceneId, 3);
    EXPECT_EQ(got->viewId, want.viewId);
    EXPECT_EQ(got->intrinsics.width, 64);
    EXPECT_EQ(got->intrinsics.height, 48);
    EXPECT_DOUBLE_EQ(got->intrinsics.fx, 60);
    EXPECT_DOUBLE_EQ(got->intrinsics.fy, 61);
    EXPECT_DOUBLE_EQ(got->intrinsics.cx, 31.5);
    EXPECT_DOUBLE_EQ(got->intrinsics.cy, 23.5);
    EXPECT_TRUE(sameImage(got->color, want.color));
    ASSERT_EQ(got->depth.type(), CV_32F);
    for (int r = 0; r < 48; ++r)
      for (int c = 0; c < 64; ++c) {
        const float w = want.depth.at<float>(r, c), g = got->depth.at<float>(r, c);
        if (w == 0)
          EXPECT_EQ(g, 0.f);
        else
          EXPECT_NEAR(g, w, 0.5 * bop::kDepthScale * 1e-3 + 1e-6);  // half a 0.1 mm step
      }
    // The cloud is the depth seen through the view's own camera.
    const cv::Vec3f p = got->cloud.at<cv::Vec3f>(20, 30);
    const Eigen::Vector3d q = got->intrinsics.backproject(30, 20, got->depth.at<float>(20, 30));
    EXPECT_NEAR(p[0], q.x(), 1e-6);
    EXPECT_NEAR(p[2], q.z(), 1e-6);
    EXPECT_TRUE(std::isnan(got->cloud.at<cv::Vec3f>(12, 3)[2]));
    ASSERT_TRUE(got->cameraToScene.has_value());
    expectPoseNear(*got->cameraToScene, *want.cameraToScene);

    ASSERT_EQ(got->instances.size(), 3u);
    for (std::size_t i = 0; i < 3; ++i) {
      const GtInstance& w = want.instances[i];
      const GtInstance& g = got->instances[i];
      EXPECT_EQ(g.objectId, w.objectId);
      EXPECT_EQ(g.instanceIndex, w.instanceIndex);
      expectPoseNear(g.pose, w.pose);
      EXPECT_EQ(g.label, w.label);
      EXPECT_EQ(g.provenance, w.provenance);
      EXPECT_EQ(g.visibleFraction, w.visibleFraction);
      ASSERT_EQ(g.stats.has_value(), w.stats.has_value());
      if (w.stats) {
        EXPECT_EQ(g.stats->pxCountAll, w.stats->pxCountAll);
        EXPECT_EQ(g.stats->pxCountValid, w.stats->pxCountValid);
        EXPECT_EQ(g.stats->pxCountVisib, w.stats->pxCountVisib);
        EXPECT_EQ(g.stats->visibFract, w.stats->visibFract);
        EXPECT_EQ(g.stats->bboxObj, w.stats->bboxObj);
        EXPECT_EQ(g.stats->bboxVisib, w.stats->bboxVisib);
      }
    }
    // The all-zero visible mask of the occluded instance is kept as a mask, not dropped.
    ASSERT_EQ(got->masks.size(), 3u);
    ASSERT_EQ(got->masksVisib.size(), 3u);
    for (std::size_t i = 0; i < 3; ++i) {
      EXPECT_TRUE(sameImage(got->masks[i], want.masks[i])) << "mask " << i;
      EXPECT_TRUE(sameImage(got->masksVisib[i], want.masksVisib[i])) << "mask_visib " << i;
    }
    // The cheap path gives the same ground truth without images.
    const auto inst = ds->instances(0, vi);
    ASSERT_EQ(inst.size(), 3u);
    EXPECT_EQ(inst[2].label, VisibilityLabel::FullyOccluded);
  }
}

TEST(BopRoundTrip, IndexFilesFollowTheBopLayout) {
  const auto d = test::makeBopTestData();
  const fs::path root = test::freshDir("bop_layout");
  test::writeBopTestData(d, root);
  const fs::path scene = root / "test" / "000003";
  for (const char* f : {"rgb/000005.png", "depth/000005.png", "mask/000005_000002.png",
                        "mask_visib/000000_000001.png"})
    EXPECT_TRUE(fs::exists(scene / f)) << f;
  EXPECT_TRUE(fs::exists(root / "models" / "obj_000002.ply"));

  const json info = json::parse(readTextFile(scene / "scene_gt_info.json"));
  const json& list = info.at("5");
  ASSERT_EQ(list.size(), 3u);
  EXPECT_EQ(list[0].at("px_count_visib"), 350);
  EXPECT_EQ(list[0].at("bbox_obj"), json::array({10, 12, 20, 20}));
  EXPECT_EQ(list[1], json({{"visib_fract", 0.4}}));  // a fraction only: nothing invented
  EXPECT_EQ(list[2], json::object());

  const json gt = json::parse(readTextFile(scene / "scene_gt.json"));
  const Eigen::Vector3d t = d.views[1].instances[1].pose.translation() * 1000.0;
  EXPECT_NEAR(gt.at("5")[1].at("cam_t_m2c")[2].get<double>(), t.z(), 1e-9);  // mm
  EXPECT_EQ(gt.at("5")[1].at("obj_id"), 2);

  const json cam = json::parse(readTextFile(scene / "scene_camera.json"));
  EXPECT_EQ(cam.at("0").at("depth_scale"), bop::kDepthScale);
  const Eigen::Isometry3d w2c = d.views[0].cameraToScene->inverse();
  EXPECT_NEAR(cam.at("0").at("cam_t_w2c")[0].get<double>(), w2c.translation().x() * 1e3, 1e-9);

  const json models = json::parse(readTextFile(root / "models" / "models_info.json"));
  EXPECT_NEAR(models.at("1").at("diameter").get<double>(), d.meshes[0].diameter() * 1e3, 1e-3);
  EXPECT_NEAR(models.at("1").at("size_x").get<double>(), 100.0, 1e-3);
  EXPECT_NEAR(models.at("1").at("min_y").get<double>(), -30.0, 1e-3);
  EXPECT_EQ(models.at("1").at("name"), "cereal_box");
  EXPECT_FALSE(models.at("2").contains("name"));
}

TEST(BopRoundTrip, DepthScaleOfTheFileIsHonoured) {
  const auto d = test::makeBopTestData();
  const fs::path root = test::freshDir("bop_depth_scale");
  test::writeBopTestData(d, root);
  const fs::path scene = root / "test" / "000003";
  // Rewrite view 0 as a tool with 1 mm units would: 1234 counts = 1.234 m.
  cv::Mat counts(48, 64, CV_16U, cv::Scalar(1234));
  counts.at<uint16_t>(0, 0) = 0;
  ASSERT_TRUE(cv::imwrite((scene / "depth" / "000000.png").string(), counts));
  json cam = json::parse(readTextFile(scene / "scene_camera.json"));
  cam["0"]["depth_scale"] = 1.0;
  writeTextAtomically(scene / "scene_camera.json", cam.dump());

  const auto ds = openBopDataset(root);
  const auto v = ds->view(0, 0);
  EXPECT_NEAR(v->depth.at<float>(10, 10), 1.234f, 1e-6);
  EXPECT_EQ(v->depth.at<float>(0, 0), 0.f);
  EXPECT_NEAR(v->cloud.at<cv::Vec3f>(10, 10)[2], 1.234f, 1e-6);
}

TEST(BopRoundTrip, OpeningReadsNoImages) {
  const auto d = test::makeBopTestData();
  const fs::path root = test::freshDir("bop_lazy");
  test::writeBopTestData(d, root);
  const fs::path rgb = root / "test" / "000003" / "rgb" / "000005.png";
  std::ofstream(rgb, std::ios::trunc) << "not a png";
  const auto ds = openBopDataset(root);  // fine: images are not touched
  EXPECT_EQ(ds->viewCount(), 2u);
  EXPECT_NO_THROW(ds->view(0, 0));
  try {
    ds->view(0, 1);
    FAIL() << "a broken image must not load";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("000005.png"), std::string::npos) << e.what();
  }
}

TEST(BopRoundTrip, TrainingViewsGoToTheTrainSplit) {
  const auto d = test::makeBopTestData();
  const fs::path root = test::freshDir("bop_train");
  auto writer = makeBopWriter(root);
  writer->writeModel(d.models[0], d.meshes[0], cv::Mat(), cv::Mat());
  TrainingViewData tv;
  tv.intrinsics = d.views[0].intrinsics;
  tv.color = d.views[0].color;
  tv.cloud = cv::Mat(48, 64, CV_32FC3, cv::Vec3f(0.01f, 0.02f, 0.5f));
  tv.objectIndices = {0, 65, 64 * 47 + 63};
  tv.cameraToObject = test::testPose(0.4, {0, 0, 1}, {0.1, 0.2, -0.5});
  writer->writeTrainingView(d.models[0], 7, tv);
  writer->finish();

  const fs::path train = root / "train" / "000001";
  const cv::Mat mask =
      cv::imread((train / "mask_visib" / "000007_000000.png").string(), cv::IMREAD_GRAYSCALE);
  ASSERT_FALSE(mask.empty());
  EXPECT_EQ(cv::countNonZero(mask), 3);
  EXPECT_EQ(mask.at<uchar>(1, 1), 255);
  EXPECT_TRUE(fs::exists(train / "rgb" / "000007.png"));
  const cv::Mat depth = cv::imread((train / "depth" / "000007.png").string(), cv::IMREAD_ANYDEPTH);
  EXPECT_EQ(depth.at<uint16_t>(3, 3), 5000);  // 0.5 m at 0.1 mm per count

  const json gt = json::parse(readTextFile(train / "scene_gt.json"));
  const Eigen::Isometry3d m2c = tv.cameraToObject.inverse();
  EXPECT_NEAR(gt.at("7")[0].at("cam_t_m2c")[1].get<double>(), m2c.translation().y() * 1e3, 1e-9);
  EXPECT_EQ(gt.at("7")[0].at("obj_id"), 1);
}

// Training views written to train/ are read back (they were written and then ignored): each
// annotated instance of a train/ image is a training view of its object, with the colour, the
// depth as a cloud, the object's pixels from its visible mask and the pose from scene_gt.json.
TEST(BopRoundTrip, TrainingViewsReadBack) {
  const auto d = test::makeBopTestData();
  const fs::path root = test::freshDir("bop_train_read");
  auto writer = makeBopWriter(root);
  writer->writeModel(d.models[0], d.meshes[0], cv::Mat(), cv::Mat());
  writer->writeView(d.scene, d.views[0]);  // a test split, so train/ holds the training views
  std::vector<TrainingViewData> written;
  for (int i = 0; i < 2; ++i) {
    TrainingViewData tv;
    tv.intrinsics = d.views[0].intrinsics;
    tv.color = d.views[0].color.clone();
    tv.color.at<cv::Vec3b>(2, 2) = cv::Vec3b(10, 20, 30 + i);
    tv.cloud = cloudFromDepth(cv::Mat(48, 64, CV_32F, cv::Scalar(0.5f + 0.1f * i)), tv.intrinsics);
    tv.objectIndices = {0, 65, 64 * 47 + 63 - i};
    tv.cameraToObject = test::testPose(0.4 + i, {0, 0, 1}, {0.1, 0.2, -0.5});
    writer->writeTrainingView(d.models[0], i, tv);
    written.push_back(tv);
  }
  writer->finish();

  const auto ds = openDataset(root);
  const ObjectModel* m = ds->model(d.models[0].id);
  ASSERT_NE(m, nullptr);
  ASSERT_EQ(m->trainingViews.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    const TrainingViewData r = readTrainingView(m->trainingViews[i]);
    const TrainingViewData& w = written[i];
    EXPECT_TRUE(sameImage(r.color, w.color));
    EXPECT_EQ(r.objectIndices, w.objectIndices);
    expectPoseNear(r.cameraToObject, w.cameraToObject);
    EXPECT_DOUBLE_EQ(r.intrinsics.fx, w.intrinsics.fx);
    EXPECT_DOUBLE_EQ(r.intrinsics.cy, w.intrinsics.cy);
    EXPECT_EQ(r.intrinsics.width, 64);
    ASSERT_EQ(r.cloud.size(), w.cloud.size());
    EXPECT_NEAR(r.cloud.at<cv::Vec3f>(10, 20)[2], w.cloud.at<cv::Vec3f>(10, 20)[2], 1e-4);
    EXPECT_NEAR(r.cloud.at<cv::Vec3f>(10, 20)[0], w.cloud.at<cv::Vec3f>(10, 20)[0], 1e-4);
  }

  // A mask of another size, and a colour image given as depth: refused with the file named.
  const fs::path train = root / "train" / "000001";
  cv::imwrite((train / "mask_visib" / "000001_000000.png").string(),
              cv::Mat(10, 10, CV_8U, cv::Scalar(255)));
  test::expectErrorNaming([&] { readTrainingView(m->trainingViews[1]); }, "000001_000000.png");
  fs::copy_file(train / "rgb" / "000000.png", train / "depth" / "000000.png",
                fs::copy_options::overwrite_existing);
  test::expectErrorNaming([&] { readTrainingView(m->trainingViews[0]); }, "000000.png");
}

TEST(BopRoundTrip, ViewsOfDifferentSizesAndJpegColour) {
  auto d = test::makeBopTestData();
  View& small = d.views[1];
  cv::resize(small.color, small.color, {32, 24});
  cv::resize(small.depth, small.depth, {32, 24}, 0, 0, cv::INTER_NEAREST);
  small.intrinsics.cx = 15.5;
  small.intrinsics.cy = 11.5;
  small.masks.clear();
  small.masksVisib.clear();
  const fs::path root = test::freshDir("bop_sizes");
  test::writeBopTestData(d, root);
  // One camera.json cannot describe both sizes, so there is none.
  EXPECT_FALSE(fs::exists(root / "camera.json"));
  // Colour as JPEG, as many BOP datasets ship it.
  const fs::path rgb = root / "test" / "000003" / "rgb";
  ASSERT_TRUE(cv::imwrite((rgb / "000000.jpg").string(), d.views[0].color));
  fs::remove(rgb / "000000.png");

  const auto ds = openBopDataset(root);
  const auto big = ds->view(0, 0);
  EXPECT_EQ(big->color.size(), cv::Size(64, 48));
  EXPECT_EQ(big->masks.size(), 3u);
  const auto got = ds->view(0, 1);
  EXPECT_EQ(got->intrinsics.width, 32);
  EXPECT_EQ(got->depth.size(), cv::Size(32, 24));
  EXPECT_TRUE(got->masks.empty());
  EXPECT_EQ(got->instances.size(), 3u);
}

TEST(BopRoundTrip, PointOnlyModelsBecomePointPly) {
  const fs::path root = test::freshDir("bop_points");
  ObjectModel m;
  m.id = 4;
  cv::Mat xyz(3, 1, CV_32FC3);
  xyz.at<cv::Vec3f>(0) = {0, 0, 0};
  xyz.at<cv::Vec3f>(1) = {0.1f, 0, 0};
  xyz.at<cv::Vec3f>(2) = {0, 0.2f, 0};
  auto writer = makeBopWriter(root);
  writer->writeModel(m, Mesh(), xyz, cv::Mat());
  writer->finish();
  const auto ds = openBopDataset(root);
  ASSERT_EQ(ds->models().size(), 1u);
  EXPECT_NEAR(ds->models()[0].diameter, std::sqrt(0.05), 1e-6);
  EXPECT_EQ(ds->mesh(4)->vertices.size(), 3u);
}

}  // namespace
}  // namespace gts

namespace gts {
namespace {

// models_info's symmetries are read in metres and written back in BOP's millimetres; bad ones
// are refused by name.
TEST(BopSymmetries, ReadAndWrittenBack) {
  const auto d = test::makeBopTestData();
  const fs::path root = test::freshDir("bop_symmetries");
  test::writeBopTestData(d, root);
  const fs::path info = root / "models" / "models_info.json";
  json models = json::parse(readTextFile(info));
  models["1"]["symmetries_discrete"] = {{-1, 0, 0, 0, 0, -1, 0, 0, 0, 0, 1, 20, 0, 0, 0, 1}};
  models["2"]["symmetries_continuous"] = {{{"axis", {0, 0, 2}}, {"offset", {0, 0, 30}}}};
  writeTextAtomically(info, models.dump());
  const auto ds = openBopDataset(root);
  const ObjectModel* one = ds->model(1);
  const ObjectModel* two = ds->model(2);
  ASSERT_TRUE(one && two);
  ASSERT_EQ(one->discreteSymmetries.size(), 1u);
  EXPECT_NEAR(one->discreteSymmetries[0](0, 0), -1.0, 1e-12);
  EXPECT_NEAR(one->discreteSymmetries[0].translation().z(), 0.020, 1e-12);  // mm -> m
  ASSERT_EQ(two->continuousSymmetries.size(), 1u);
  EXPECT_NEAR(two->continuousSymmetries[0].axis.z(), 1.0, 1e-12);  // normalised
  EXPECT_NEAR(two->continuousSymmetries[0].offset.z(), 0.030, 1e-12);

  const fs::path copy = test::freshDir("bop_symmetries_copy");
  NullProgress progress;
  convertDataset(*ds, DatasetFormat::Bop, copy / "out", {}, progress);
  const json written = json::parse(readTextFile(copy / "out" / "models" / "models_info.json"));
  EXPECT_NEAR(written.at("1").at("symmetries_discrete")[0][11].get<double>(), 20.0, 1e-9);
  EXPECT_NEAR(written.at("2").at("symmetries_continuous")[0].at("offset")[2].get<double>(), 30.0,
              1e-9);

  for (const json& bad :
       {json{{{"axis", {0, 0, 0}}, {"offset", {0, 0, 0}}}}, json{{{"axis", {0, 0, 1}}}}}) {
    models["2"]["symmetries_continuous"] = bad;
    writeTextAtomically(info, models.dump());
    EXPECT_THROW(openBopDataset(root), Error) << bad.dump();
  }
  models["2"].erase("symmetries_continuous");
  models["1"]["symmetries_discrete"] = {{1, 2, 3}};
  writeTextAtomically(info, models.dump());
  try {
    openBopDataset(root);
    ADD_FAILURE() << "a 3-number matrix was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("models_info.json"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("symmetries_discrete 0"), std::string::npos) << e.what();
  }
  models["1"]["symmetries_discrete"] = {{2, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1}};
  writeTextAtomically(info, models.dump());
  EXPECT_THROW(openBopDataset(root), Error);
}

}  // namespace
}  // namespace gts
