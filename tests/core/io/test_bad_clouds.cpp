// Clouds and meshes that are damaged or hostile: every problem is refused with a gts::Error that
// names the file (or, for a single absurd point, treated as no measurement), and nothing that
// passes can reach the renderer in a shape that would abort the program.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <string>

#include "gts/common/error.h"
#include "gts/common/numbers.h"
#include "gts/dataset/plausible.h"
#include "gts/io/atomic_file.h"
#include "gts/io/mesh_io.h"
#include "gts/io/pcd_io.h"
#include "test_support.h"

namespace fs = std::filesystem;

namespace gts {
namespace {

// Runs `f`, which must throw a gts::Error whose message holds `file` and `problem`.
void expectError(const std::function<void()>& f, const std::string& file,
                 const std::string& problem) {
  try {
    f();
    ADD_FAILURE() << "no gts::Error; expected one about " << file << ": " << problem;
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(file), std::string::npos) << what;
    EXPECT_NE(what.find(problem), std::string::npos) << what;
  }
}

// POINTS is WIDTH x HEIGHT unless `withPoints` is false (the line is optional).
std::string header(const std::string& fields, const std::string& size, const std::string& type,
                   const std::string& count, long long width, long long height,
                   const std::string& data, bool withPoints = true) {
  return "# .PCD v0.7\nVERSION 0.7\nFIELDS " + fields + "\nSIZE " + size + "\nTYPE " + type +
         "\nCOUNT " + count + "\nWIDTH " + std::to_string(width) + "\nHEIGHT " +
         std::to_string(height) + "\nVIEWPOINT 0 0 0 1 0 0 0\n" +
         (withPoints ? "POINTS " + std::to_string(width * height) + "\n" : std::string()) +
         "DATA " + data + "\n";
}

fs::path write(const std::string& name, const std::string& text) {
  const fs::path file = test::freshDir("bad_clouds") / name;
  writeTextAtomically(file, text);
  return file;
}

// A 20 x 10 organized ASCII cloud of a plane at z = 1 seen by fx = fy = 100, cx = 9.5, cy = 4.5.
std::string planeBody(int width = 20, int height = 10) {
  std::string body;
  for (int v = 0; v < height; ++v)
    for (int u = 0; u < width; ++u)
      body += formatNumber((u - 9.5) / 100.0) + " " + formatNumber((v - 4.5) / 100.0) +
              " 1 4278190335\n";
  return body;
}

TEST(BadClouds, AsciiTextTokenIsRefusedWithItsLine) {
  std::string body = planeBody();
  body.replace(body.find(" 1 "), 3, " one ");  // the first point's z
  const fs::path f =
      write("text_token.pcd",
            header("x y z rgb", "4 4 4 4", "F F F F", "1 1 1 1", 20, 10, "ascii") + body);
  expectError([&] { readOrganizedPcd(f); }, "text_token.pcd",
              "line 12: 'one' is not a value of field 'z'");
}

TEST(BadClouds, AsciiDecimalCommaIsRefused) {
  std::string body = planeBody();
  body.replace(body.find('.'), 1, ",");
  const fs::path f = write(
      "comma.pcd", header("x y z rgb", "4 4 4 4", "F F F F", "1 1 1 1", 20, 10, "ascii") + body);
  expectError([&] { readOrganizedPcd(f); }, "comma.pcd", "is not a value of field 'x'");
}

TEST(BadClouds, AsciiMissingAndExtraValuesAndPoints) {
  const std::string h = header("x y z rgb", "4 4 4 4", "F F F F", "1 1 1 1", 20, 10, "ascii");
  std::string shortLine = planeBody();
  shortLine.replace(shortLine.find(" 4278190335\n"), 12, "\n");
  expectError([&] { readOrganizedPcd(write("short.pcd", h + shortLine)); }, "short.pcd",
              "3 values where point 0 needs 4");
  std::string body = planeBody();
  const std::string half = body.substr(0, body.find('\n', body.size() / 2) + 1);
  expectError([&] { readOrganizedPcd(write("few.pcd", h + half)); }, "few.pcd",
              "ASCII body ends after 99");
  expectError([&] { readOrganizedPcd(write("many.pcd", h + body + "0 0 1 0\n")); }, "many.pcd",
              "more than the 200 points");
}

TEST(BadClouds, AsciiReadsWhatPclWrites) {
  // The packed colour is written as the integer of its bits, NaN as "nan".
  std::string body = planeBody();
  body.replace(0, body.find('\n'), "nan nan nan 4278190335");
  const fs::path f =
      write("pcl_style.pcd",
            header("x y z rgb", "4 4 4 4", "F F F F", "1 1 1 1", 20, 10, "ascii") + body);
  const OrganizedCloud c = readOrganizedPcd(f);
  EXPECT_TRUE(std::isnan(c.xyz.at<cv::Vec3f>(0, 0)[2]));
  EXPECT_FLOAT_EQ(c.xyz.at<cv::Vec3f>(9, 19)[0], float(0.095));
  EXPECT_EQ(c.color.at<cv::Vec3b>(5, 5), cv::Vec3b(255, 0, 0));  // 0xff0000ff: blue in BGR
}

// SIZE 4294967300 used to pass as 4 after truncation through int.
TEST(BadClouds, HeaderNumbersThatOverflow) {
  expectError(
      [&] {
        readOrganizedPcd(write(
            "size.pcd", header("x y z", "4294967300 4 4", "F F F", "1 1 1", 20, 10, "binary")));
      },
      "size.pcd", "SIZE value 4294967300 is larger than 8");
  expectError(
      [&] {
        readOrganizedPcd(write(
            "count.pcd", header("x y z", "4 4 4", "F F F", "4294967297 1 1", 20, 10, "binary")));
      },
      "count.pcd", "COUNT value 4294967297 is larger than");
  expectError(
      [&] {
        readOrganizedPcd(write("points.pcd", header("x y z", "4 4 4", "F F F", "1 1 1", 2000000000,
                                                    2000000000, "binary", false)));
      },
      "points.pcd", "WIDTH x HEIGHT 2000000000 x 2000000000 is more than");
  expectError(
      [&] {
        readOrganizedPcd(write("points2.pcd", header("x y z", "4 4 4", "F F F", "1 1 1", 2000000000,
                                                     2000000000, "binary")));
      },
      "points2.pcd", "POINTS value 4000000000000000000 is larger than 2147483647");
  expectError(
      [&] {
        readOrganizedPcd(
            write("huge_ascii.pcd",
                  header("x y z", "4 4 4", "F F F", "1 1 1", 40000, 40000, "ascii") + "0 0 1\n"));
      },
      "huge_ascii.pcd", "truncated");
}

TEST(BadClouds, CompressedBodyThatCannotUnpackToItsSize) {
  std::string text = header("x y z", "4 4 4", "F F F", "1 1 1", 20000, 10000, "binary_compressed");
  const std::uint32_t sizes[2] = {16, 20000u * 10000u * 12u};
  text.append(reinterpret_cast<const char*>(sizes), sizeof sizes);
  text.append(16, '\0');
  expectError([&] { readOrganizedPcd(write("lzf.pcd", text)); }, "lzf.pcd",
              "cannot unpack to the 2400000000 bytes");
}

// One point at x = 3e38 used to give a zero focal length and an Embree abort in `visibility`.
TEST(BadClouds, AbsurdPointIsNoMeasurementAndTheCameraSurvives) {
  std::string body = planeBody();
  body.replace(0, body.find('\n'), "3e38 0 1 4278190335");
  const fs::path f = write(
      "absurd.pcd", header("x y z rgb", "4 4 4 4", "F F F F", "1 1 1 1", 20, 10, "ascii") + body);
  const OrganizedCloud c = readOrganizedPcd(f);
  EXPECT_TRUE(std::isnan(c.xyz.at<cv::Vec3f>(0, 0)[0]));
  const CameraIntrinsics k = intrinsicsFromCloud(c.xyz, f);
  EXPECT_NEAR(k.fx, 100, 1e-3);
  EXPECT_NEAR(k.cx, 9.5, 1e-3);
  EXPECT_TRUE(problemWithIntrinsics(k).empty());
}

TEST(BadClouds, AFewWrongPointsDoNotMoveTheCamera) {
  cv::Mat xyz(10, 20, CV_32FC3);
  for (int v = 0; v < 10; ++v)
    for (int u = 0; u < 20; ++u)
      xyz.at<cv::Vec3f>(v, u) = cv::Vec3f(float((u - 9.5) / 100), float((v - 4.5) / 100), 1.f);
  xyz.at<cv::Vec3f>(3, 3) = cv::Vec3f(5.f, -5.f, 1.f);  // far from where its pixel looks
  xyz.at<cv::Vec3f>(7, 12) = cv::Vec3f(-9.f, 9.f, 1.f);
  const CameraIntrinsics k = intrinsicsFromCloud(xyz, "wrong_points.pcd");
  EXPECT_NEAR(k.fx, 100, 1e-3);
  EXPECT_NEAR(k.fy, 100, 1e-3);
  EXPECT_NEAR(k.cy, 4.5, 1e-3);
}

TEST(BadClouds, CloudNotInCameraCoordinatesIsRefusedByName) {
  cv::Mat xyz(10, 20, CV_32FC3);
  for (int v = 0; v < 10; ++v)
    for (int u = 0; u < 20; ++u)  // a scrambled organisation: no pinhole camera sees this
      xyz.at<cv::Vec3f>(v, u) = cv::Vec3f(float(((u * 7 + v * 3) % 20 - 9.5) / 100),
                                          float(((v * 5 + u) % 10) / 100.0), 1.f);
  expectError([&] { intrinsicsFromCloud(xyz, "scrambled.pcd"); }, "scrambled.pcd",
              "lie where one pinhole camera would see them");
}

TEST(BadMeshes, NonFiniteAndAbsurdVerticesAreRefused) {
  const fs::path dir = test::freshDir("bad_meshes");
  writeTextAtomically(dir / "nan.obj", "v 0 0 0\nv 1 0 0\nv nan 1 0\nf 1 2 3\n");
  expectError([&] { readMesh(dir / "nan.obj"); }, "nan.obj", "vertex has a non-finite coordinate");
  writeTextAtomically(dir / "far.obj", "v 0 0 0\nv 1 0 0\nv 1e30 1 0\nf 1 2 3\n");
  expectError([&] { readMesh(dir / "far.obj"); }, "far.obj", "vertex 2 is");
  writeTextAtomically(dir / "nan.ply",
                      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float "
                      "y\nproperty float z\nelement face 1\nproperty list uchar int "
                      "vertex_indices\nend_header\n0 0 0\n1 0 0\n0 nan 0\n3 0 1 2\n");
  expectError([&] { readMesh(dir / "nan.ply"); }, "nan.ply", "vertex 2 is not finite");
}

// Found by fuzzing (tests/fuzz/corpus/ply/found-timeout-huge-empty-element.ply): an element with
// no properties and a count of 10^18 looped for ever; a count that is not an integer passed as
// the largest one.
TEST(BadMeshes, ElementCountsThatAreHugeOrNotIntegers) {
  const fs::path dir = test::freshDir("bad_meshes");
  const std::string tail =
      "element vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\n"
      "property list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
  writeTextAtomically(dir / "empty.ply",
                      "ply\nformat ascii 1.0\nelement junk 1000000000000000000\n" + tail);
  EXPECT_EQ(readMesh(dir / "empty.ply").triangles.size(), 1u);
  writeTextAtomically(dir / "count.ply",
                      "ply\nformat ascii 1.0\nelement junk 155555555555555555555.0\n" + tail);
  expectError([&] { readMesh(dir / "count.ply"); }, "count.ply", "bad PLY header line");
}

// Found by fuzzing (tests/fuzz/corpus/ply/found-crash-float-face-index.ply): a float-typed index
// list with 2.6e9 in it was converted to int (undefined behaviour) instead of being refused.
TEST(BadMeshes, FaceIndicesThatAreNotVertexNumbers) {
  const fs::path dir = test::freshDir("bad_meshes");
  const std::string head =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar float vertex_indices\nend_header\n"
      "0 0 0\n1 0 0\n0 1 0\n";
  writeTextAtomically(dir / "good.ply", head + "3 0 1 2\n");
  EXPECT_EQ(readMesh(dir / "good.ply").triangles.size(), 1u);
  for (const char* bad : {"2617250000", "1.5", "-1", "nan"}) {
    writeTextAtomically(dir / "bad.ply", head + "3 0 " + std::string(bad) + " 2\n");
    expectError([&] { readMesh(dir / "bad.ply"); }, "bad.ply", "which is not a vertex number");
  }
}

// The binary body of a 2 x 2 cloud of x y z floats, 1 m in front of the camera.
std::string twoByTwoBody() {
  std::string body(4 * 12, '\0');
  for (int i = 0; i < 4; ++i) {
    const float p[3] = {0.1f * float(i % 2) - 0.05f, 0.1f * float(i / 2) - 0.05f, 1.0f};
    std::memcpy(&body[std::size_t(i) * 12], p, 12);
  }
  return body;
}

// Found by fuzzing (tests/fuzz/corpus/pcd/found-crash-blank-header-line.pcd): PCL stops reading
// a header at a line of blanks and then crashed reading the body; such a header is refused
// before PCL sees it. Empty lines and CRLF line ends stay readable.
TEST(BadClouds, BlankHeaderLineIsRefusedBeforePcl) {
  const std::string fields = header("x y z", "4 4 4", "F F F", "1 1 1", 2, 2, "binary");
  std::string body = twoByTwoBody();
  const fs::path blank = write("blank.pcd", "\r\n" + fields + body);
  expectError([&] { readOrganizedPcd(blank); }, "blank.pcd", "line 1 is blank");
  const fs::path spaces = write("spaces.pcd", "  \n" + fields + body);
  expectError([&] { readPcdPoints(spaces); }, "spaces.pcd", "is blank");
  const fs::path empty = write("empty-line.pcd", "\n" + fields + body);
  EXPECT_EQ(readOrganizedPcd(empty).xyz.total(), 4u);
  std::string crlf;
  for (char c : fields)
    crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
  EXPECT_EQ(readOrganizedPcd(write("crlf.pcd", crlf + body)).xyz.total(), 4u);
}

// Found by fuzzing (tests/fuzz/corpus/pcd/found-crash-header-line-in-body.pcd): PCL reads on past
// DATA while the lines look like header lines, so a binary body starting with "COLUMNS" redefined
// the fields and PCL asked for terabytes. Refused before PCL sees it.
TEST(BadClouds, BinaryBodyThatReadsLikeAHeaderLineIsRefused) {
  const std::string fields = header("x y z", "4 4 4", "F F F", "1 1 1", 2, 2, "binary");
  std::string body(4 * 12, '\x01');
  for (const std::string& start :
       {std::string("COLUMNS "), std::string("\n\n# x\nWIDTH 9\n"), std::string("\nFIELDSx")}) {
    std::string bad = body;
    bad.replace(0, start.size(), start);
    const fs::path file = write("header-in-body.pcd", fields + bad);
    expectError([&] { readOrganizedPcd(file); }, "header-in-body.pcd",
                "body starts like a header line");
  }
  // A body that merely starts with a newline byte (a float's low byte, say) stays readable.
  std::string ok = body;
  ok[0] = '\n';
  EXPECT_EQ(readOrganizedPcd(write("newline-body.pcd", fields + ok)).xyz.total(), 4u);
}

// A valid body whose first byte is '#' (the generator wrote such a binary_compressed training
// view: its compressed size's low byte was 0x23) was refused as "starts like a header line".
// PCL skips such a line and reads the body from where it starts, so must we.
TEST(BadClouds, BinaryBodyStartingWithAHashIsRead) {
  const std::string fields = header("x y z", "4 4 4", "F F F", "1 1 1", 2, 2, "binary");
  std::string body = twoByTwoBody();
  body[0] = '#';  // x of the first point: 0x23 as its lowest byte changes it by 1e-9
  const OrganizedCloud c = readOrganizedPcd(write("hash-body.pcd", fields + body));
  ASSERT_EQ(c.xyz.total(), 4u);
  float x0;
  std::memcpy(&x0, body.data(), 4);
  EXPECT_EQ(c.xyz.at<cv::Vec3f>(0, 0)[0], x0);
  EXPECT_FLOAT_EQ(c.xyz.at<cv::Vec3f>(1, 1)[1], 0.05f);
}

}  // namespace
}  // namespace gts
