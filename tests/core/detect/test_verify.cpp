// Pose-based verification: a held-out view at its true pose is confirmed by every modality, the
// same view 3 cm off is not, and the tolerances come from the models alone.
#include <gtest/gtest.h>

#include <iostream>

#include "detect_data.h"
#include "gts/detect/training.h"
#include "gts/detect/verify.h"
#include "gts/io/willow_format.h"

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
  const Tolerances tol = learnTolerances(models);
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
  const VerifyIndex index(models);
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

}  // namespace
}  // namespace gts::detect
