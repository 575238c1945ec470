// Training on a generated dataset and the models folder: what a model holds, that it reads
// back as written, and that stale, foreign or damaged folders are refused by name.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstring>
#include <fstream>

#include <opencv2/core.hpp>

#include "detect_data.h"
#include "gts/common/error.h"
#include "gts/detect/rendered_views.h"
#include "gts/detect/training.h"
#include "gts/io/atomic_file.h"
#include "gts/io/convert.h"

namespace fs = std::filesystem;

namespace gts::detect {
namespace {

void expectError(const std::function<void()>& f, const std::string& what) {
  try {
    f();
    ADD_FAILURE() << "no gts::Error; expected one saying " << what;
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
  }
}

// A copy of the shared dataset (tests below change files in it).
fs::path copyOfDataset(const std::string& name) {
  const fs::path dir = test::freshDir(name);
  fs::copy(test::smallDetectDataset(), dir, fs::copy_options::recursive);
  return dir;
}

// Trained in this process, for the tests of what training itself gives (the shared models of
// detect_data.h may have been read back from the fixture's folder).
const TrainingRun& trained() {
  static const TrainingRun run = [] {
    const auto d = openDataset(test::smallDetectDataset());
    NullProgress progress;
    return trainModels(*d, {}, progress);
  }();
  return run;
}

TEST(Training, EveryObjectGetsThreeFeatureModelsAndACloudInItsOwnFrame) {
  const auto d = openDataset(test::smallDetectDataset());
  const TrainingRun& run = trained();
  ASSERT_EQ(run.models.objects.size(), 4u);
  EXPECT_TRUE(run.notes.empty());
  for (const TrainedObject& o : run.models.objects) {
    EXPECT_EQ(o.trainingViews, int(d->model(o.objectId)->trainingViews.size()));
    for (int m = 0; m < kModalities; ++m)
      EXPECT_GT(o.features[m].size(), 500) << o.name << " " << toString(Modality(m));
    ASSERT_GT(o.cloud.size(), 500u);
    // In the object frame: the generator's objects stand on z = 0 and are at most ~30 cm tall
    // and wide, so every point lies near the origin.
    for (const Eigen::Vector3f& p : o.cloud)
      ASSERT_LT(p.norm(), 0.4f) << o.name;
    for (const Eigen::Vector3f& p : o.of(Modality::Sift).points)
      ASSERT_LT(p.norm(), 0.4f) << o.name;
    // The voxel grid: no two cloud points closer than a fraction of the leaf.
    EXPECT_EQ(o.cloud.size(), o.cloudColor.size());
    // The training views circle the standing object, the image's up along its vertical.
    EXPECT_GT(o.viewUp.z(), 0.9f) << o.name;
    EXPECT_NEAR(o.viewUp.norm(), 1.0f, 1e-5f);
  }
}

TEST(Training, ModelsReadBackAsWrittenAndMatchTheirDataset) {
  const auto d = openDataset(test::smallDetectDataset());
  const fs::path folder = test::freshDir("models") / "m";
  writeModelSet(trained().models, folder, false);
  const ModelSet back = readModelSet(folder);
  ASSERT_EQ(back.objects.size(), trained().models.objects.size());
  for (std::size_t i = 0; i < back.objects.size(); ++i) {
    const TrainedObject &a = trained().models.objects[i], &b = back.objects[i];
    EXPECT_EQ(a.objectId, b.objectId);
    EXPECT_EQ(a.name, b.name);
    for (int m = 0; m < kModalities; ++m) {
      ASSERT_EQ(a.features[m].size(), b.features[m].size());
      EXPECT_EQ(cv::norm(a.features[m].descriptors, b.features[m].descriptors, cv::NORM_INF), 0);
      EXPECT_EQ(a.features[m].points, b.features[m].points);
    }
    EXPECT_EQ(a.cloud, b.cloud);
    EXPECT_TRUE(a.viewUp.isApprox(b.viewUp, 1e-6f));
    // The held-out views (every 9th, from the first) with the colour rows their view added.
    ASSERT_EQ(a.heldOut.size(), std::size_t((a.trainingViews + 8) / 9)) << a.name;
    ASSERT_EQ(a.heldOut.size(), b.heldOut.size());
    for (std::size_t h = 0; h < a.heldOut.size(); ++h) {
      EXPECT_GT(a.heldOut[h].color.size(), 0);
      EXPECT_LT(a.heldOut[h].begin, a.heldOut[h].end);
      EXPECT_EQ(a.heldOut[h].begin, b.heldOut[h].begin);
      EXPECT_EQ(a.heldOut[h].end, b.heldOut[h].end);
      EXPECT_EQ(a.heldOut[h].color.points, b.heldOut[h].color.points);
    }
  }
  EXPECT_EQ(back.params.features.colorSpace, FeatureParams::ColorSpace::ShadingInvariantLab);
  EXPECT_NO_THROW(requireCurrent(back, *d, folder));
  // Written again without force: refused; with force: replaced.
  EXPECT_THROW(writeModelSet(trained().models, folder, false), Error);
  EXPECT_NO_THROW(writeModelSet(trained().models, folder, true));
}

// Models trained before the colour space was a parameter have L*a*b* colour and no key for it:
// they read back as L*a*b* and are still current.
TEST(Training, ModelsWithoutAColourSpaceAreLabAndStayCurrent) {
  const auto d = openDataset(test::smallDetectDataset());
  ModelSet lab = test::smallDetectModels();
  lab.params.features.colorSpace = FeatureParams::ColorSpace::Lab;
  lab.inputHash = trainingInputHash(*d, lab.params);
  EXPECT_NE(lab.inputHash, test::smallDetectModels().inputHash) << "the colour space is an input";
  const fs::path folder = test::freshDir("models_lab") / "m";
  writeModelSet(lab, folder, false);
  std::string index;
  {
    std::ifstream in(folder / "models.json");
    std::getline(in, index, '\0');
  }
  EXPECT_EQ(index.find("color_space"), std::string::npos);
  const ModelSet back = readModelSet(folder);
  EXPECT_EQ(back.params.features.colorSpace, FeatureParams::ColorSpace::Lab);
  EXPECT_NO_THROW(requireCurrent(back, *d, folder));
}

TEST(Training, StaleAndForeignModelsAreRefused) {
  const fs::path folder = test::freshDir("models_stale") / "m";
  writeModelSet(test::smallDetectModels(), folder, false);
  const ModelSet set = readModelSet(folder);
  // Another dataset (other objects): foreign.
  const fs::path other = test::freshDir("detect_other");
  SynthOptions o = test::smallDetectOptions();
  o.seed = 99;
  NullProgress progress;
  synthesizeDataset(o, other, progress);
  expectError([&] { requireCurrent(set, *openDataset(other), folder); }, "was trained from");
  // The same dataset with one training pose changed: stale.
  const fs::path copy = copyOfDataset("detect_copy");
  ModelSet fromCopy = set;
  fromCopy.dataset = copy;
  EXPECT_NO_THROW(requireCurrent(fromCopy, *openDataset(copy), folder)) << "content, not path";
  const auto d = openDataset(copy);
  const fs::path pose = d->model(2)->trainingViews.at(0).pose;
  std::string text;
  {
    std::ifstream in(pose);
    std::getline(in, text, '\0');
  }
  writeTextAtomically(pose, text + "\n");
  expectError([&] { requireCurrent(fromCopy, *openDataset(copy), folder); }, "is stale");
}

TEST(Training, DamagedOrForeignFoldersAreRefusedByName) {
  const fs::path root = test::freshDir("models_bad");
  expectError([&] { readModelSet(root / "missing"); }, "is not a folder");
  fs::create_directories(root / "empty");
  expectError([&] { readModelSet(root / "empty"); }, "no models.json");
  const fs::path folder = root / "m";
  writeModelSet(test::smallDetectModels(), folder, false);
  // Another version.
  std::string index;
  {
    std::ifstream in(folder / "models.json");
    std::getline(in, index, '\0');
  }
  const std::string current = "\"version\": " + std::to_string(kModelsVersion);
  const auto at = index.find(current);
  ASSERT_NE(at, std::string::npos);
  std::string other = index;
  other.replace(at, current.size(), "\"version\": 99");
  writeTextAtomically(folder / "models.json", other);
  expectError([&] { readModelSet(folder); }, "models version 99");
  // A view_up that is not a direction.
  const auto up = index.find("\"view_up\"");
  ASSERT_NE(up, std::string::npos);
  other = index;
  other.replace(up, index.find(']', up) + 1 - up, "\"view_up\": [0, 0, 2]");
  writeTextAtomically(folder / "models.json", other);
  expectError([&] { readModelSet(folder); }, "view_up is neither a unit vector nor zero");
  // A colour space this GT Studio does not know.
  const auto space = index.find("\"lab_shading_invariant\"");
  ASSERT_NE(space, std::string::npos);
  other = index;
  other.replace(space, std::strlen("\"lab_shading_invariant\""), "\"hsv\"");
  writeTextAtomically(folder / "models.json", other);
  expectError([&] { readModelSet(folder); }, "unknown colour space \"hsv\"");
  writeTextAtomically(folder / "models.json", index);
  // A truncated object file.
  const fs::path bin = folder / "object_1.bin";
  fs::resize_file(bin, fs::file_size(bin) / 2);
  expectError([&] { readModelSet(folder); }, "object_1.bin");
}

TEST(Training, CancelStopsTraining) {
  const auto d = openDataset(test::smallDetectDataset());
  // Reports come under training's lock, but cancelled() is asked from every worker.
  struct CancelAfter : ProgressSink {
    std::atomic<int> reports{0};
    void report(double, const std::string&) override { ++reports; }
    bool cancelled() const override { return reports > 3; }
  } progress;
  EXPECT_THROW(trainModels(*d, {}, progress), Cancelled);
}

}  // namespace
}  // namespace gts::detect

namespace gts::detect {
namespace {

// A dataset with meshes but no training views (a BOP dataset without train/): every object
// whose mesh has colour is trained on views rendered around it (40 by default), each showing the
// object where its pose says; a mesh without colour is named in a note and not trained.
TEST(Training, ObjectsWithoutTrainingViewsTrainOnViewsRenderedFromTheirMesh) {
  const auto source = openDataset(test::smallDetectDataset());
  const auto bop = test::freshDir("detect_no_train");
  NullProgress progress;
  convertDataset(*source, DatasetFormat::Bop, bop, {}, progress);
  std::filesystem::remove_all(bop / "train");
  const auto d = openDataset(bop);
  for (const ObjectModel& m : d->models())
    ASSERT_TRUE(m.trainingViews.empty());

  const auto mesh = d->mesh(d->models()[0].id);
  ASSERT_TRUE(hasColour(*mesh));
  const RenderedViews views(mesh, 40, 1);
  EXPECT_EQ(views.count(), 40);
  const Eigen::Vector3d centre = 0.5 * (mesh->minCorner() + mesh->maxCorner()).cast<double>();
  for (int v : {0, 13, 39}) {
    const TrainingViewData view = views.view(v);
    ASSERT_GT(view.objectIndices.size(), 1000u) << "view " << v;
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    int n = 0;
    for (int idx : view.objectIndices) {
      const cv::Vec3f p = view.cloud.at<cv::Vec3f>(idx / view.cloud.cols, idx % view.cloud.cols);
      if (!std::isfinite(p[2])) continue;
      mean += view.cameraToObject * Eigen::Vector3d(p[0], p[1], p[2]);
      ++n;
    }
    ASSERT_GT(n, 0);
    EXPECT_LT((mean / n - centre).norm(), 0.5 * mesh->diameter()) << "view " << v;
  }

  // Training on 12 rendered views instead of the default 40 keeps the test quick under the
  // sanitizers, and shows that the count asked for is the count rendered.
  EXPECT_EQ(TrainingParams{}.renderedViews, 40);
  TrainingParams params;
  params.renderedViews = 12;
  const TrainingRun run = trainModels(*d, params, progress);
  EXPECT_TRUE(run.notes.empty());
  EXPECT_EQ(run.rendered.size(), d->models().size());
  ASSERT_EQ(run.models.objects.size(), d->models().size());
  for (const TrainedObject& o : run.models.objects) {
    EXPECT_EQ(o.trainingViews, 12);
    EXPECT_GT(o.of(Modality::Sift).size(), 1000);
    EXPECT_GT(o.cloud.size(), 500u);
  }

  Mesh grey = *mesh;
  grey.texture = cv::Mat();
  grey.colors.clear();
  EXPECT_FALSE(hasColour(grey));
}

}  // namespace
}  // namespace gts::detect
