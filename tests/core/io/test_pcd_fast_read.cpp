// The direct decoder of compressed Kinect clouds (pcd_compressed.cpp) gives exactly what PCL's
// reader gives: on the real organized clouds in ../shared/data/pcl (each also rewritten
// uncompressed by PCL, which the general path reads), and on implausible points; a
// corrupt compressed body is an error naming the file.
#include <gtest/gtest.h>

#include <pcl/PCLPointCloud2.h>
#include <pcl/io/pcd_io.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <vector>

#include "gts/common/error.h"
#include "gts/io/pcd_io.h"
#include "test_support.h"

namespace gts {
namespace {

namespace fs = std::filesystem;

// Bit-equal images: the same NaNs at the same pixels, the same values elsewhere.
void expectSame(const OrganizedCloud& a, const OrganizedCloud& b) {
  ASSERT_EQ(a.xyz.size(), b.xyz.size());
  ASSERT_EQ(a.xyz.type(), b.xyz.type());
  ASSERT_EQ(a.color.empty(), b.color.empty());
  int compared = 0;
  for (int r = 0; r < a.xyz.rows; ++r)
    for (int c = 0; c < a.xyz.cols; ++c) {
      const cv::Vec3f p = a.xyz.at<cv::Vec3f>(r, c), q = b.xyz.at<cv::Vec3f>(r, c);
      for (int k = 0; k < 3; ++k) {
        if (std::isnan(p[k]) || std::isnan(q[k])) {
          ASSERT_EQ(std::isnan(p[k]), std::isnan(q[k])) << r << "," << c;
        } else {
          ASSERT_EQ(p[k], q[k]) << r << "," << c;
        }
      }
      if (!a.color.empty()) {
        ASSERT_EQ(a.color.at<cv::Vec3b>(r, c), b.color.at<cv::Vec3b>(r, c)) << r << "," << c;
      }
      ++compared;
    }
  EXPECT_EQ(compared, a.xyz.rows * a.xyz.cols);
}

// `file` rewritten by PCL without compression: readOrganizedPcd then takes PCL's reader.
fs::path uncompressedCopy(const fs::path& file, const fs::path& dir) {
  pcl::PCLPointCloud2 cloud;
  Eigen::Vector4f origin;
  Eigen::Quaternionf orientation;
  int version = 0;
  EXPECT_EQ(pcl::PCDReader().read(file.string(), cloud, origin, orientation, version), 0);
  const fs::path out = dir / (file.stem().string() + "_binary.pcd");
  EXPECT_EQ(pcl::PCDWriter().writeBinary(out.string(), cloud, origin, orientation), 0);
  return out;
}

class RealCloud : public ::testing::TestWithParam<const char*> {};

TEST_P(RealCloud, DecodesAsPclsReaderDoes) {
  const fs::path file = test::sharedData(std::string("pcl/") + GetParam());
  ASSERT_TRUE(fs::exists(file)) << file;
  const fs::path dir = test::freshDir("pcd_fast");
  const OrganizedCloud fast = readOrganizedPcd(file);
  const OrganizedCloud general = readOrganizedPcd(uncompressedCopy(file, dir));
  ASSERT_EQ(fast.xyz.rows, 480);
  expectSame(fast, general);
}

// The organized ones (milk.pcd and milk_color.pcd are object clouds, one row of points).
INSTANTIATE_TEST_SUITE_P(Kinect, RealCloud,
                         ::testing::Values("milk_cartoon_all_small_clorox.pcd",
                                           "table_scene_mug_stereo_textured.pcd"));

// A written cloud with colour and points no sensor measures (3e38 m away, infinite, NaN).
OrganizedCloud oddCloud() {
  OrganizedCloud c;
  c.xyz.create(6, 8, CV_32FC3);
  c.color.create(6, 8, CV_8UC3);
  for (int r = 0; r < 6; ++r)
    for (int k = 0; k < 8; ++k) {
      c.xyz.at<cv::Vec3f>(r, k) = cv::Vec3f(0.01f * k, 0.02f * r, 1.0f + 0.001f * (r + k));
      c.color.at<cv::Vec3b>(r, k) = cv::Vec3b(uchar(10 * r), uchar(20 * k), uchar(r + k));
    }
  c.xyz.at<cv::Vec3f>(1, 2) = cv::Vec3f(3e38f, 0, 1);
  c.xyz.at<cv::Vec3f>(2, 3) = cv::Vec3f(0, std::numeric_limits<float>::infinity(), 1);
  c.xyz.at<cv::Vec3f>(3, 4) = cv::Vec3f::all(std::numeric_limits<float>::quiet_NaN());
  return c;
}

TEST(PcdFastRead, ImplausiblePointsAreNoMeasurementAsOnTheGeneralPath) {
  const fs::path dir = test::freshDir("pcd_fast_odd");
  writePcd(dir / "odd.pcd", oddCloud(), PcdEncoding::BinaryCompressed);
  writePcd(dir / "odd_binary.pcd", oddCloud(), PcdEncoding::Binary);
  const OrganizedCloud fast = readOrganizedPcd(dir / "odd.pcd");
  expectSame(fast, readOrganizedPcd(dir / "odd_binary.pcd"));
  EXPECT_TRUE(std::isnan(fast.xyz.at<cv::Vec3f>(1, 2)[0]));
  EXPECT_TRUE(std::isnan(fast.xyz.at<cv::Vec3f>(2, 3)[1]));
  EXPECT_EQ(fast.color.at<cv::Vec3b>(5, 7), cv::Vec3b(50, 140, 12));
}

TEST(PcdFastRead, ACorruptCompressedBodyIsAnErrorNamingTheFile) {
  const fs::path dir = test::freshDir("pcd_fast_corrupt");
  const fs::path file = dir / "corrupt.pcd";
  writePcd(file, oddCloud(), PcdEncoding::BinaryCompressed);
  // Overwrite the LZF stream (after the header and the two sizes) with bytes that cannot
  // unpack to the size the body promises.
  std::string bytes;
  {
    std::ifstream in(file, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  const std::size_t body = bytes.find("DATA binary_compressed\n") + 23 + 8;
  ASSERT_LT(body + 16, bytes.size());
  for (std::size_t i = body; i < bytes.size(); ++i)
    bytes[i] = char(0xE0);  // back-references before the start
  std::ofstream(file, std::ios::binary | std::ios::trunc) << bytes;
  try {
    readOrganizedPcd(file);
    FAIL() << "a corrupt body was read";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("corrupt.pcd"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace gts
