// Pose-based verification: a held-out view at its true pose is confirmed by every modality, the
// same view 3 cm off is not, and the tolerances come from the models alone.
#include <gtest/gtest.h>

#include <iostream>

#include "detect_data.h"
#include "gts/detect/training.h"
#include "gts/detect/verify.h"
#include "gts/io/willow_format.h"
#include "gts/synth/objects.h"
#include "gts/synth/textures.h"

namespace gts::detect {
namespace {

TEST(Verify, TheTruePoseIsConfirmedAndAWrongOneIsNot) {
  const auto d = openDataset(test::smallDetectDataset());
  ModelSet models;
  TrainingViewData held;
  const int target = 3;
  for (const ObjectModel& m : d->models()) {
    ObjectTrainer t(m.id, m.name, {});
    for (std::size_t v = 0; v < m.trainingViews.size(); ++v) {
      TrainingViewData view = readWillowTrainingView(m.trainingViews[v]);
      if (m.id == target && v == 5)
        held = std::move(view);
      else
        t.add(view);
    }
    models.objects.push_back(t.finish());
  }
  const double eps3d = 0.01;
  const VerifyIndex index(models);
  const Tolerances tol = index.learnTolerances();
  std::cout << "tolerances: sift " << tol[0] << ", colour " << tol[1] << ", shape " << tol[2]
            << "\n";
  for (float t : tol)
    EXPECT_GT(t, 0.f);
  EXPECT_LT(tol[1], 30.f) << "L*a*b* units";

  cv::Mat mask = cv::Mat::zeros(held.cloud.size(), CV_8U);
  for (int i : held.objectIndices)
    mask.data[i] = 255;
  FeatureParams fp;
  fp.stride = 4;
  std::array<Features, kModalities> f;
  for (int m = 0; m < kModalities; ++m)
    f[std::size_t(m)] =
        computeFeatures(Modality(m), {held.color, held.cloud, mask, held.intrinsics}, fp);
  const std::array<const Features*, kModalities> test{&f[0], &f[1], &f[2]};
  const Eigen::Isometry3d truth = held.cameraToObject.inverse();
  Eigen::Isometry3d off = truth;
  off.pretranslate(Eigen::Vector3d(0.03, 0.0, 0.0));
  const auto good = index.verify(target - 1, truth, test, eps3d, tol);
  const auto bad = index.verify(target - 1, off, test, eps3d, tol);
  for (int m = 0; m < kModalities; ++m) {
    std::cout << toString(Modality(m)) << ": " << good[std::size_t(m)] << " at the truth, "
              << bad[std::size_t(m)] << " 3 cm off, of " << f[std::size_t(m)].size() << "\n";
    EXPECT_GT(good[std::size_t(m)], f[std::size_t(m)].size() / 2) << toString(Modality(m));
    EXPECT_LT(bad[std::size_t(m)], good[std::size_t(m)] * 2 / 3) << toString(Modality(m));
  }
  // Another object's models at the same pose confirm less by SIFT.
  const auto other = index.verify(0, truth, test, eps3d, tol);
  EXPECT_LT(other[0], good[0] / 2);
}

// r_color comes from the models alone: held-out training views at their true pose confirm
// more of their colour than it, and the look-alike (same mesh and print, another hue) less.
TEST(Verify, TheColourThresholdIsLearntFromHeldOutTrainingViews) {
  const auto d = openDataset(test::smallDetectDataset());
  NullProgress progress;
  const ModelSet models = trainModels(*d, {}, progress).models;
  const VerifyIndex index(models);
  const Tolerances tol = index.learnTolerances();
  const double rColor = index.learnColorRatio(0.01, tol[1]);
  std::cout << "learnt r_color " << rColor << "\n";
  EXPECT_GT(rColor, 0.3);
  EXPECT_LT(rColor, 1.0);

  // The generator's catalogue says which training object is a look-alike of which.
  const auto catalogue = synth::buildCatalogue(test::smallDetectOptions(), synth::PhotoLibrary());
  int original = -1, lookAlike = -1;
  for (const synth::ObjectSpec& o : catalogue)
    if (!o.imposter && o.family >= 0)
      original = catalogue[std::size_t(o.family)].id, lookAlike = o.id;
  ASSERT_GT(lookAlike, 0) << "the small preset has a look-alike pair";
  auto indexOf = [&](int id) {
    for (std::size_t i = 0; i < models.objects.size(); ++i)
      if (models.objects[i].objectId == id) return int(i);
    return -1;
  };
  const TrainedObject& a = models.objects[std::size_t(indexOf(original))];
  ASSERT_FALSE(a.heldOut.empty());
  for (const TrainedObject::HeldOutView& h : a.heldOut) {
    const std::array<const Features*, kModalities> test{nullptr, &h.color, nullptr};
    auto share = [&](int object) {
      std::array<int, kModalities> onSurface{};
      const auto confirmed =
          index.verify(object, Eigen::Isometry3d::Identity(), test, 0.01, tol, &onSurface);
      return colorShare(confirmed[1], onSurface[1], h.color.size());
    };
    const double own = share(indexOf(original)), other = share(indexOf(lookAlike));
    EXPECT_GT(own, rColor);
    EXPECT_LT(other, rColor) << "the look-alike's colour would pass";
  }
  // Models without held-out views fall back.
  ModelSet bare = models;
  for (TrainedObject& o : bare.objects)
    o.heldOut.clear();
  EXPECT_EQ(VerifyIndex(bare).learnColorRatio(0.01, tol[1], 0.5), 0.5);
}

}  // namespace
}  // namespace gts::detect
