// The detector's dense features on a real generated training view: where they are computed,
// what they hold, and that a descriptor finds itself again when the view's light changes.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <opencv2/flann.hpp>

#include "detect_data.h"
#include "gts/detect/features.h"
#include "gts/io/willow_format.h"

namespace gts::detect {
namespace {

struct View {
  TrainingViewData data;
  cv::Mat mask;
};

View trainingView(int object, int index) {
  const auto d = openDataset(test::smallDetectDataset());
  View v;
  v.data = readWillowTrainingView(d->model(object)->trainingViews.at(std::size_t(index)));
  v.mask = cv::Mat::zeros(v.data.cloud.size(), CV_8U);
  for (int i : v.data.objectIndices)
    v.mask.data[i] = 255;
  return v;
}

TEST(Features, OnTheGridInsideTheMaskWhereThereIsDepth) {
  const View v = trainingView(1, 0);
  const FeatureInput in{v.data.color, v.data.cloud, v.mask, v.data.intrinsics};
  FeatureParams p;
  p.stride = 5;
  for (int m = 0; m < kModalities; ++m) {
    const Features f = computeFeatures(Modality(m), in, p);
    ASSERT_GT(f.size(), 50) << toString(Modality(m));
    EXPECT_EQ(f.descriptors.rows, f.size());
    for (int i = 0; i < f.size(); ++i) {
      const cv::Point px = f.pixels[i];
      EXPECT_EQ(px.x % 5, 2);
      EXPECT_EQ(px.y % 5, 2);
      EXPECT_TRUE(v.mask.at<uchar>(px));
      const cv::Vec3f c = v.data.cloud.at<cv::Vec3f>(px);
      EXPECT_EQ(f.points[i], Eigen::Vector3f(c[0], c[1], c[2]));
    }
  }
  EXPECT_EQ(computeFeatures(Modality::Sift, in, p).descriptors.cols, 128);
  EXPECT_EQ(computeFeatures(Modality::Color, in, p).descriptors.cols, 3);
  EXPECT_EQ(computeFeatures(Modality::Shape, in, p).descriptors.cols, 60);
  // An empty mask gives no features and no error.
  const cv::Mat none = cv::Mat::zeros(v.mask.size(), CV_8U);
  EXPECT_EQ(
      computeFeatures(Modality::Sift, {v.data.color, v.data.cloud, none, v.data.intrinsics}, p)
          .size(),
      0);
}

TEST(Features, ColourIsLabAndShapeContextsAreHistograms) {
  const View v = trainingView(2, 3);
  cv::Mat red(v.data.color.size(), CV_8UC3, cv::Scalar(0, 0, 255));
  FeatureParams lab;
  lab.colorSpace = FeatureParams::ColorSpace::Lab;
  const Features c =
      computeFeatures(Modality::Color, {red, v.data.cloud, v.mask, v.data.intrinsics}, lab);
  ASSERT_GT(c.size(), 0);
  EXPECT_NEAR(c.descriptors.at<float>(0, 0), 53.2, 0.5);  // L* of sRGB red
  EXPECT_NEAR(c.descriptors.at<float>(0, 1), 80.1, 1.0);  // a*
  EXPECT_NEAR(c.descriptors.at<float>(0, 2), 67.2, 1.0);  // b*
  const Features s =
      computeFeatures(Modality::Shape, {v.data.color, v.data.cloud, v.mask, v.data.intrinsics}, {});
  ASSERT_GT(s.size(), 0);
  int nonEmpty = 0;
  for (int i = 0; i < s.size(); ++i) {
    const double sum = cv::sum(s.descriptors.row(i))[0];
    if (sum > 0) {
      EXPECT_NEAR(sum, 1.0, 1e-4);
      ++nonEmpty;
    }
  }
  EXPECT_GT(nonEmpty, s.size() / 2) << "most points have edges within 6 cm";
}

// A face in shadow: the same red at half its sRGB values (a fifth of the light). Its L*a*b*
// moves by tens of units, its shading-invariant colour by less than the tolerance the detector
// learns (about 2.5 units); green stays far from red in both.
TEST(Features, ShadingInvariantColourBarelyMovesInShadow) {
  const View v = trainingView(2, 3);
  auto colourOf = [&](const cv::Scalar& bgr, FeatureParams::ColorSpace space) {
    const cv::Mat image(v.data.color.size(), CV_8UC3, bgr);
    FeatureParams p;
    p.colorSpace = space;
    const Features f =
        computeFeatures(Modality::Color, {image, v.data.cloud, v.mask, v.data.intrinsics}, p);
    EXPECT_GT(f.size(), 0);
    return f.size() > 0 ? cv::Vec3f(f.descriptors.ptr<float>(0)) : cv::Vec3f();
  };
  using Space = FeatureParams::ColorSpace;
  const cv::Scalar lit(40, 30, 220), shadow(20, 15, 110), green(40, 200, 30);
  EXPECT_GT(cv::norm(colourOf(lit, Space::Lab) - colourOf(shadow, Space::Lab)), 20.0);
  EXPECT_LT(cv::norm(colourOf(lit, Space::ShadingInvariantLab) -
                     colourOf(shadow, Space::ShadingInvariantLab)),
            3.0);
  EXPECT_GT(cv::norm(colourOf(lit, Space::ShadingInvariantLab) -
                     colourOf(green, Space::ShadingInvariantLab)),
            50.0);
  EXPECT_EQ(colorSpaceFromString(toString(Space::Lab)), Space::Lab);
  EXPECT_EQ(colorSpaceFromString("lab_shading_invariant"), Space::ShadingInvariantLab);
  EXPECT_THROW(colorSpaceFromString("hsv"), std::invalid_argument);
}

TEST(Features, SiftDescriptorsFindThemselvesUnderOtherLight) {
  const View v = trainingView(3, 5);
  cv::Mat darker;
  v.data.color.convertTo(darker, -1, 0.7, 10);
  FeatureParams p;
  p.stride = 6;
  const Features a =
      computeFeatures(Modality::Sift, {v.data.color, v.data.cloud, v.mask, v.data.intrinsics}, p);
  const Features b =
      computeFeatures(Modality::Sift, {darker, v.data.cloud, v.mask, v.data.intrinsics}, p);
  ASSERT_EQ(a.size(), b.size());
  cv::flann::Index index(a.descriptors, cv::flann::KDTreeIndexParams(4));
  cv::Mat nn, dist;
  index.knnSearch(b.descriptors, nn, dist, 1, cv::flann::SearchParams(64));
  int same = 0;
  for (int i = 0; i < b.size(); ++i)
    same += nn.at<int>(i, 0) == i;
  EXPECT_GT(same, b.size() * 8 / 10) << same << " of " << b.size();
}

TEST(Features, VoxelGridKeepsOnePerVoxel) {
  Features f;
  f.descriptors = cv::Mat::zeros(4, 2, CV_32F);
  for (int i = 0; i < 4; ++i)
    f.descriptors.at<float>(i, 0) = float(i);
  f.points = {{0.001f, 0.001f, 0.5f},
              {0.004f, 0.002f, 0.501f},
              {0.006f, 0.001f, 0.5f},
              {-0.001f, 0.001f, 0.5f}};
  f.pixels.assign(4, cv::Point(0, 0));
  const Features d = voxelDownsample(f, 0.005);
  ASSERT_EQ(d.size(), 3);  // the first two share a voxel
  EXPECT_EQ(d.descriptors.at<float>(0, 0), 0.f);
  EXPECT_EQ(d.descriptors.at<float>(1, 0), 2.f);
  EXPECT_EQ(d.descriptors.at<float>(2, 0), 3.f);
}

}  // namespace
}  // namespace gts::detect
