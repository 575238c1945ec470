#include "gts/io/pcd_io.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <functional>

#include <opencv2/core.hpp>

#include "gts/common/error.h"
#include "test_support.h"

namespace fs = std::filesystem;

namespace gts {
namespace {

OrganizedCloud makeCloud(int w, int h) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  OrganizedCloud c;
  c.xyz.create(h, w, CV_32FC3);
  c.color.create(h, w, CV_8UC3);
  for (int r = 0; r < h; ++r)
    for (int u = 0; u < w; ++u) {
      const float z = 0.5f + 0.001f * float(r * w + u) / 3.0f;
      c.xyz.at<cv::Vec3f>(r, u) =
          (r + u) % 7 == 0 ? cv::Vec3f(nan, nan, nan) : cv::Vec3f(0.1f * u / 3, -0.2f * r / 7, z);
      c.color.at<cv::Vec3b>(r, u) = cv::Vec3b(r * 10 % 256, u * 20 % 256, (r * u) % 256);
    }
  return c;
}

bool sameBits(const cv::Mat& a, const cv::Mat& b) {
  if (a.size() != b.size() || a.type() != b.type()) return false;
  for (int r = 0; r < a.rows; ++r)
    if (std::memcmp(a.ptr(r), b.ptr(r), a.cols * a.elemSize()) != 0) return false;
  return true;
}

void expectErrorNaming(const std::function<void()>& f, const std::string& name) {
  try {
    f();
    FAIL() << "no gts::Error for " << name;
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
  }
}

class PcdRoundTrip : public ::testing::TestWithParam<PcdEncoding> {};

TEST_P(PcdRoundTrip, OrganizedCloudIsBitExact) {
  const fs::path file = test::freshDir("pcd_rt") / "cloud.pcd";
  const OrganizedCloud in = makeCloud(32, 24);
  writePcd(file, in, GetParam());
  const OrganizedCloud out = readOrganizedPcd(file);
  ASSERT_EQ(out.xyz.size(), in.xyz.size());
  EXPECT_TRUE(sameBits(out.xyz, in.xyz));  // NaN patterns included
  EXPECT_TRUE(sameBits(out.color, in.color));
  // Nothing but the target is left in the folder (no temporary file).
  EXPECT_EQ(std::distance(fs::directory_iterator(file.parent_path()), fs::directory_iterator()), 1);
}

INSTANTIATE_TEST_SUITE_P(AllEncodings, PcdRoundTrip,
                         ::testing::Values(PcdEncoding::Ascii, PcdEncoding::Binary,
                                           PcdEncoding::BinaryCompressed));

TEST(PcdIo, PointListRoundTripDropsNaNAndIsUnorganized) {
  const fs::path file = test::freshDir("pcd_list") / "3D_model.pcd";
  OrganizedCloud in = makeCloud(10, 10);
  in.xyz = in.xyz.reshape(3, 100);
  in.color = in.color.reshape(3, 100);
  writePcd(file, in);
  EXPECT_EQ(readPcdHeader(file).height, 1);
  EXPECT_EQ(readPcdHeader(file).width, 100);
  const OrganizedCloud out = readPcdPoints(file);
  int finite = 0;
  for (int i = 0; i < 100; ++i)
    finite += std::isfinite(in.xyz.at<cv::Vec3f>(i)[0]);
  EXPECT_EQ(out.xyz.rows, finite);
  EXPECT_EQ(out.xyz.cols, 1);
  EXPECT_EQ(out.color.rows, finite);
  expectErrorNaming([&] { readOrganizedPcd(file); }, "3D_model.pcd");
}

TEST(PcdIo, CloudWithoutColourHasEmptyColour) {
  const fs::path file = test::freshDir("pcd_xyz") / "xyz.pcd";
  OrganizedCloud in = makeCloud(8, 8);
  in.color.release();
  writePcd(file, in, PcdEncoding::Binary);
  const OrganizedCloud out = readOrganizedPcd(file);
  EXPECT_TRUE(out.color.empty());
  EXPECT_TRUE(sameBits(out.xyz, in.xyz));
}

TEST(PcdIo, DepthAndCloudConvertBothWays) {
  CameraIntrinsics k;
  k.width = 64;
  k.height = 48;
  k.fx = 60;
  k.fy = 61;
  k.cx = 31.5;
  k.cy = 23.5;
  cv::Mat depth(48, 64, CV_32F, cv::Scalar(0));
  for (int r = 0; r < 48; ++r)
    for (int c = 0; c < 64; ++c)
      if ((r * c) % 5) depth.at<float>(r, c) = 0.6f + 0.01f * r;
  const cv::Mat cloud = cloudFromDepth(depth, k);
  EXPECT_TRUE(std::isnan(cloud.at<cv::Vec3f>(0, 0)[2]));
  const cv::Mat back = depthFromCloud(cloud);
  EXPECT_EQ(cv::norm(back, depth, cv::NORM_INF), 0.0);
  const CameraIntrinsics fit = intrinsicsFromCloud(cloud);
  EXPECT_NEAR(fit.fx, 60, 1e-3);
  EXPECT_NEAR(fit.fy, 61, 1e-3);
  EXPECT_NEAR(fit.cx, 31.5, 1e-3);
  EXPECT_NEAR(fit.cy, 23.5, 1e-3);
  EXPECT_EQ(fit.width, 64);
  EXPECT_EQ(fit.height, 48);
}

TEST(PcdIo, IntrinsicsNeedEnoughPoints) {
  cv::Mat cloud(10, 10, CV_32FC3, cv::Scalar(0.1, 0.1, 1.0));
  expectErrorNaming([&] { intrinsicsFromCloud(cloud, "few.pcd"); }, "few.pcd");
}

TEST(PcdIo, IntrinsicsOfKinectCloud) {
  const fs::path file = test::sharedData("pcl/milk_cartoon_all_small_clorox.pcd");
  const OrganizedCloud c = readOrganizedPcd(file);
  ASSERT_EQ(c.xyz.cols, 640);
  ASSERT_EQ(c.xyz.rows, 480);
  EXPECT_FALSE(c.color.empty());
  const CameraIntrinsics k = intrinsicsFromCloud(c.xyz, file);
  EXPECT_NEAR(k.fx, 525.0, 525.0 * 1e-3);
  EXPECT_NEAR(k.fy, 525.0, 525.0 * 1e-3);
  EXPECT_NEAR(k.cx, 319.5, 319.5 * 1e-3);
  EXPECT_NEAR(k.cy, 239.5, 239.5 * 1e-3);
  EXPECT_EQ(k.width, 640);
  EXPECT_EQ(k.height, 480);
}

TEST(PcdIo, IntrinsicsOfStereoCloud) {
  const fs::path file = test::sharedData("pcl/table_scene_mug_stereo_textured.pcd");
  const OrganizedCloud c = readOrganizedPcd(file);
  const CameraIntrinsics k = intrinsicsFromCloud(c.xyz, file);
  EXPECT_NEAR(k.fx, 964.36, 964.36 * 1e-3);
  EXPECT_NEAR(k.fy, 964.36, 964.36 * 1e-3);
  EXPECT_EQ(k.width, 640);
  EXPECT_EQ(k.height, 480);
}

TEST(PcdIo, MissingFileIsNamed) {
  const fs::path file = test::freshDir("pcd_missing") / "nothere.pcd";
  expectErrorNaming([&] { readOrganizedPcd(file); }, "nothere.pcd");
  expectErrorNaming([&] { readPcdHeader(file); }, "nothere.pcd");
}

// Cuts a written file in half for each encoding: every reader must notice.
TEST_P(PcdRoundTrip, TruncatedFileIsNamed) {
  const fs::path dir = test::freshDir("pcd_trunc");
  const fs::path full = dir / "full.pcd", cut = dir / "cut_cloud.pcd";
  writePcd(full, makeCloud(40, 30), GetParam());
  std::string bytes;
  {
    std::ifstream in(full, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  std::ofstream(cut, std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  expectErrorNaming([&] { readOrganizedPcd(cut); }, "cut_cloud.pcd");
}

TEST(PcdIo, GarbageAndMissingXyzAreNamed) {
  const fs::path dir = test::freshDir("pcd_bad");
  std::ofstream(dir / "garbage.pcd") << "this is not a point cloud\n";
  expectErrorNaming([&] { readOrganizedPcd(dir / "garbage.pcd"); }, "garbage.pcd");
  std::ofstream(dir / "noxyz.pcd")
      << "VERSION 0.7\nFIELDS a b\nSIZE 4 4\nTYPE F F\nCOUNT 1 1\n"
         "WIDTH 2\nHEIGHT 2\nPOINTS 4\nDATA ascii\n1 2\n3 4\n5 6\n7 8\n";
  expectErrorNaming([&] { readOrganizedPcd(dir / "noxyz.pcd"); }, "noxyz.pcd");
  try {
    readOrganizedPcd(dir / "noxyz.pcd");
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("'x'"), std::string::npos) << e.what();
  }
}

TEST(PcdIo, IntFieldOfIndexPcd) {
  const fs::path dir = test::freshDir("pcd_idx");
  std::ofstream(dir / "object_indices_0000.pcd")
      << "# .PCD v0.7\nVERSION 0.7\nFIELDS idx\nSIZE 4\nTYPE I\nCOUNT 1\nWIDTH 3\nHEIGHT 1\n"
         "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 3\nDATA ascii\n5\n17\n300000\n";
  EXPECT_EQ(readPcdIntField(dir / "object_indices_0000.pcd", "idx"),
            (std::vector<int>{5, 17, 300000}));
  expectErrorNaming([&] { readPcdIntField(dir / "object_indices_0000.pcd", "index"); },
                    "object_indices_0000.pcd");
}

}  // namespace
}  // namespace gts
