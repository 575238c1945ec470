// The whole generator on the small preset: byte-identical output for a seed, a dataset that
// the readers open with the expected shape, and ground truth read back equal to what was
// computed, including fully occluded and fully visible instances.
#include <gtest/gtest.h>

#include <fstream>
#include <map>

#include <opencv2/core.hpp>

#include "gts/io/convert.h"
#include "gts/io/open_dataset.h"
#include "gts/io/pcd_io.h"
#include "gts/io/willow_format.h"
#include "gts/synth/camera_poses.h"
#include "gts/synth/generator.h"
#include "gts/synth/scene_layout.h"
#include "test_support.h"

namespace fs = std::filesystem;

namespace gts::synth {
namespace {

// Relative path -> FNV-1a hash of the file's bytes.
std::map<std::string, std::uint64_t> hashTree(const fs::path& root) {
  std::map<std::string, std::uint64_t> out;
  for (const auto& e : fs::recursive_directory_iterator(root)) {
    if (!e.is_regular_file()) continue;
    std::ifstream in(e.path(), std::ios::binary);
    std::uint64_t h = 1469598103934665603ULL;
    char buf[65536];
    while (in.read(buf, sizeof buf) || in.gcount() > 0) {
      for (std::streamsize i = 0; i < in.gcount(); ++i) {
        h ^= static_cast<unsigned char>(buf[i]);
        h *= 1099511628211ULL;
      }
    }
    out[fs::relative(e.path(), root).generic_string()] = h;
  }
  return out;
}

struct Recorder {
  std::map<std::pair<int, int>, std::vector<GtInstance>> instances;  // (scene id, view id)
  ViewObserver observer() {
    return [this](const SceneInfo& s, const View& v) { instances[{s.id, v.viewId}] = v.instances; };
  }
};

TEST(SynthDataset, SameSeedSameBytesOtherSeedDiffers) {
  NullProgress progress;
  SynthOptions o = SynthOptions::small();
  const fs::path a = test::freshDir("synth_a"), b = test::freshDir("synth_b"),
                 c = test::freshDir("synth_c");
  synthesizeDataset(o, a, progress);
  synthesizeDataset(o, b, progress);
  o.seed = 2;
  synthesizeDataset(o, c, progress);
  const auto ha = hashTree(a), hb = hashTree(b), hc = hashTree(c);
  EXPECT_GT(ha.size(), 100u);
  EXPECT_EQ(ha, hb);
  int differing = 0;
  for (const auto& [file, hash] : ha) {
    auto it = hc.find(file);
    differing += it == hc.end() || it->second != hash;
  }
  EXPECT_GT(differing, static_cast<int>(ha.size()) / 2);
}

TEST(SynthDataset, SmallPresetReadsBackWithTheComputedGroundTruth) {
  NullProgress progress;
  const SynthOptions o = SynthOptions::small();
  const fs::path dir = test::freshDir("synth_small");
  Recorder rec;
  const SynthSummary sum = synthesizeDataset(o, dir, progress, rec.observer());
  EXPECT_EQ(sum.objects, 6);
  EXPECT_EQ(sum.scenes, 3);
  EXPECT_EQ(sum.views, 12);

  auto ds = openDataset(dir);
  EXPECT_EQ(ds->format(), "willow");
  ASSERT_EQ(ds->models().size(), 6u);
  ASSERT_EQ(ds->scenes().size(), 3u);
  EXPECT_EQ(ds->viewCount(), 12u);
  ASSERT_TRUE(ds->gravity);
  EXPECT_NEAR((*ds->gravity - Eigen::Vector3d(0, 0, -1)).norm(), 0.0, 1e-9);

  int fullyOccluded = 0, fullyVisible = 0, partial = 0, total = 0;
  const CameraIntrinsics k = testIntrinsics(640, 480);
  for (std::size_t s = 0; s < ds->scenes().size(); ++s) {
    const SceneInfo& scene = ds->scenes()[s];
    ASSERT_EQ(scene.views.size(), 4u);
    for (std::size_t v = 0; v < scene.views.size(); ++v) {
      const auto& computed = rec.instances.at({scene.id, scene.views[v].id});
      const auto read = ds->instances(s, v);
      ASSERT_EQ(read.size(), computed.size());
      for (const GtInstance& c : computed) {
        SCOPED_TRACE("scene " + std::to_string(scene.id) + " view " + std::to_string(v) +
                     " object " + std::to_string(c.objectId) + "_" +
                     std::to_string(c.instanceIndex));
        EXPECT_GE(c.objectId, 1);
        EXPECT_LE(c.objectId, o.objects);  // imposters are never ground truth
        const GtInstance* r = nullptr;
        for (const auto& x : read)
          if (x.objectId == c.objectId && x.instanceIndex == c.instanceIndex) r = &x;
        ASSERT_NE(r, nullptr);
        ASSERT_TRUE(r->visibleFraction);
        EXPECT_NEAR(*r->visibleFraction, *c.visibleFraction, 1e-6);
        EXPECT_EQ(r->label, c.label);
        EXPECT_LT((r->pose.matrix() - c.pose.matrix()).cwiseAbs().maxCoeff(), 1e-6);
        // The object's pose projects into (or just beside) the image, in front of the camera.
        const ObjectModel* model = ds->model(c.objectId);
        ASSERT_NE(model, nullptr);
        const Eigen::Vector3d centre = c.pose * Eigen::Vector3d(0, 0, 0.05);
        EXPECT_GT(centre.z(), 0.3);
        const Eigen::Vector2d uv = k.project(centre);
        EXPECT_GT(uv.x(), -0.25 * k.width);
        EXPECT_LT(uv.x(), 1.25 * k.width);
        EXPECT_GT(uv.y(), -0.25 * k.height);
        EXPECT_LT(uv.y(), 1.25 * k.height);
        ++total;
        if (*c.visibleFraction < 0.01) {
          ++fullyOccluded;
        } else if (*c.visibleFraction == 1.0) {
          ++fullyVisible;
        } else {
          ++partial;
        }
      }
    }
  }
  EXPECT_EQ(total, sum.instances);
  EXPECT_EQ(fullyOccluded, sum.fullyOccluded);
  EXPECT_GT(fullyOccluded, 0);
  EXPECT_GT(fullyVisible, 0);
  EXPECT_GT(partial, 0);

  // A test view: Kinect-sized organized cloud with depth on most of it.
  const auto view = ds->view(0, 0);
  EXPECT_EQ(view->cloud.cols, 640);
  EXPECT_EQ(view->cloud.rows, 480);
  EXPECT_NEAR(view->intrinsics.fx, 525.0, 1.0);
  EXPECT_GT(cv::countNonZero(view->depth > 0), 640 * 480 / 3);

  // Training views and the model cloud of an object, in the object's frame.
  const ObjectModel& m = ds->models()[0];
  ASSERT_EQ(m.trainingViews.size(), static_cast<std::size_t>(o.trainingViews));
  const auto mesh = ds->mesh(m.id);
  const Eigen::Vector3f lo = mesh->minCorner().array() - 0.02f,
                        hi = mesh->maxCorner().array() + 0.02f;
  auto inside = [&](const Eigen::Vector3f& p) {
    return (p.array() >= lo.array()).all() && (p.array() <= hi.array()).all();
  };
  const TrainingViewData tv = readWillowTrainingView(m.trainingViews[1]);
  EXPECT_EQ(tv.cloud.cols, 320);
  EXPECT_EQ(tv.cloud.rows, 240);
  ASSERT_GT(tv.objectIndices.size(), 500u);
  for (std::size_t i = 0; i < tv.objectIndices.size(); i += 37) {
    const cv::Vec3f p = tv.cloud.at<cv::Vec3f>(tv.objectIndices[i]);
    EXPECT_TRUE(
        inside((tv.cameraToObject.cast<float>() * Eigen::Vector3f(p[0], p[1], p[2])).eval()));
  }
  const OrganizedCloud model = readPcdPoints(m.cloudFile);
  ASSERT_GT(model.xyz.rows, 500);
  for (int i = 0; i < model.xyz.rows; i += 11) {
    const cv::Vec3f p = model.xyz.at<cv::Vec3f>(i);
    EXPECT_TRUE(inside(Eigen::Vector3f(p[0], p[1], p[2])));
  }
}

TEST(SynthDataset, BopOutputCarriesTheSameStatistics) {
  NullProgress progress;
  SynthOptions o = SynthOptions::small();
  o.format = DatasetFormat::Bop;
  o.scenes = 1;
  const fs::path dir = test::freshDir("synth_bop");
  Recorder rec;
  synthesizeDataset(o, dir, progress, rec.observer());
  auto ds = openDataset(dir);
  EXPECT_EQ(ds->format(), "bop");
  ASSERT_EQ(ds->scenes().size(), 1u);
  for (std::size_t v = 0; v < ds->scenes()[0].views.size(); ++v) {
    const auto view = ds->view(0, v);
    const auto& computed = rec.instances.at({ds->scenes()[0].id, view->viewId});
    ASSERT_EQ(view->instances.size(), computed.size());
    ASSERT_EQ(view->masksVisib.size(), computed.size());
    for (std::size_t i = 0; i < computed.size(); ++i) {
      ASSERT_TRUE(view->instances[i].stats);
      const VisibilityStats &r = *view->instances[i].stats, &c = *computed[i].stats;
      EXPECT_EQ(r.pxCountAll, c.pxCountAll);
      EXPECT_EQ(r.pxCountVisib, c.pxCountVisib);
      EXPECT_EQ(r.pxCountValid, c.pxCountValid);
      EXPECT_EQ(r.bboxObj, c.bboxObj);
      EXPECT_EQ(r.bboxVisib, c.bboxVisib);
      EXPECT_NEAR(r.visibFract, c.visibFract, 1e-6);
      EXPECT_EQ(cv::countNonZero(view->masksVisib[i]), c.pxCountVisib);
    }
  }
}

// Every imposter the layouts place is recorded (no standard layout has a place for it, so the
// label sidecar holds it) where it stands, reads back from both formats and survives a
// conversion: `score` counts the detections on them.
TEST(SynthDataset, ImpostersAreRecordedWhereTheyStand) {
  NullProgress progress;
  SynthOptions o = SynthOptions::small();
  o.scenes = 2;
  o.viewsPerScene = 1;
  const SynthContext ctx(o);
  std::vector<ImposterPlacement> expected;
  for (int s = 0; s < o.scenes; ++s) {
    const SceneLayout layout = layoutScene(o, ctx.catalogue(), s);
    for (const Placement& p : layout.placements)
      if (ctx.catalogue()[std::size_t(p.object)].imposter)
        expected.push_back({layout.sceneId, ctx.catalogue()[std::size_t(p.object)].name,
                            p.modelToScene, ctx.catalogue()[std::size_t(p.object)].bounds()});
  }
  ASSERT_GE(expected.size(), 2u);
  const fs::path willow = test::freshDir("synth_imposters"), bop = test::freshDir("synth_imp_bop");
  synthesizeDataset(o, willow, progress);
  auto ds = openDataset(willow);
  convertDataset(*ds, DatasetFormat::Bop, bop, {}, progress);
  for (const auto& read : {ds->imposters, openDataset(bop)->imposters}) {
    ASSERT_EQ(read.size(), expected.size());
    for (std::size_t i = 0; i < read.size(); ++i) {
      EXPECT_EQ(read[i].sceneId, expected[i].sceneId);
      EXPECT_EQ(read[i].name, expected[i].name);
      EXPECT_LT((read[i].modelToScene.matrix() - expected[i].modelToScene.matrix()).norm(), 1e-9);
      EXPECT_LT((read[i].bounds.min() - expected[i].bounds.min()).norm(), 1e-9);
      EXPECT_LT((read[i].bounds.max() - expected[i].bounds.max()).norm(), 1e-9);
      // Standing on the table (z = 0 in the scene frame), not under or above it.
      double lowest = 1e9;
      for (int c = 0; c < 8; ++c)
        lowest = std::min(
            lowest,
            (read[i].modelToScene * read[i].bounds.corner(Eigen::AlignedBox3d::CornerType(c))).z());
      EXPECT_NEAR(lowest, 0.0, 0.002) << read[i].name;
    }
  }
}

class CountingProgress : public ProgressSink {
 public:
  explicit CountingProgress(int cancelAfter) : cancelAfter_(cancelAfter) {}
  void report(double fraction, const std::string& stage) override {
    EXPECT_GE(fraction, last_);
    EXPECT_LE(fraction, 1.0);
    EXPECT_FALSE(stage.empty());
    last_ = fraction;
    ++reports_;
  }
  bool cancelled() const override { return cancelAfter_ >= 0 && reports_ > cancelAfter_; }
  double last_ = 0;
  int reports_ = 0;

 private:
  int cancelAfter_;
};

TEST(SynthDataset, ReportsProgressAndHonoursCancel) {
  SynthOptions o = SynthOptions::small();
  o.objects = 2;
  o.scenes = 1;
  o.trainingViews = 3;
  CountingProgress p(-1);
  synthesizeDataset(o, test::freshDir("synth_progress"), p);
  EXPECT_EQ(p.last_, 1.0);
  EXPECT_GE(p.reports_, 2 * 3 + 4);  // per training view and per test view

  CountingProgress cancel(3);
  EXPECT_THROW(synthesizeDataset(o, test::freshDir("synth_cancel"), cancel), Cancelled);
  EXPECT_LE(cancel.reports_, 6);
}

TEST(SynthDataset, PresetsAndBadOptions) {
  EXPECT_EQ(SynthOptions::preset("default").objects, 35);
  EXPECT_EQ(SynthOptions::preset("default").scenes, 24);
  EXPECT_EQ(SynthOptions::preset("small").objects, 6);
  EXPECT_EQ(SynthOptions::preset("demo").objects, 8);
  EXPECT_EQ(SynthOptions::preset("demo").trainWidth, 640);
  EXPECT_THROW(SynthOptions::preset("huge"), Error);
  SynthOptions bad = SynthOptions::small();
  bad.objects = 0;
  NullProgress progress;
  EXPECT_THROW(synthesizeDataset(bad, test::freshDir("synth_bad"), progress), Error);
}

}  // namespace
}  // namespace gts::synth
