// Bad BOP input: every problem is a gts::Error whose message names the offending file.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <functional>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "gts/common/error.h"
#include "gts/io/atomic_file.h"
#include "gts/io/open_dataset.h"
#include "test_bop_data.h"
#include "test_support.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace gts {
namespace {

class BopErrors : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = test::freshDir("bop_errors");
    test::writeBopTestData(test::makeBopTestData(), root_);
    scene_ = root_ / "test" / "000003";
  }

  json load(const std::string& name) { return json::parse(readTextFile(scene_ / name)); }
  void save(const std::string& name, const std::string& text) {
    writeTextAtomically(scene_ / name, text);
  }

  // Runs `f`, which must throw a gts::Error naming `file` and mentioning `problem`.
  static void expectError(const std::function<void()>& f, const std::string& file,
                          const std::string& problem = "") {
    try {
      f();
      FAIL() << "no gts::Error; expected one about " << file;
    } catch (const Error& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(file), std::string::npos) << what;
      EXPECT_NE(what.find(problem), std::string::npos) << what;
    }
  }

  void expectOpenError(const std::string& file, const std::string& problem = "") {
    expectError([&] { openBopDataset(root_); }, file, problem);
  }

  fs::path root_, scene_;
};

TEST_F(BopErrors, CameraMatrixOfTheWrongType) {
  json cam = load("scene_camera.json");
  cam["5"]["cam_K"] = "525 0 319.5 0 525 239.5 0 0 1";
  save("scene_camera.json", cam.dump());
  expectOpenError("scene_camera.json", "\"cam_K\" must be an array of 9 numbers");
}

TEST_F(BopErrors, TranslationWithTwoNumbers) {
  json gt = load("scene_gt.json");
  gt["0"][1]["cam_t_m2c"] = {10.0, 20.0};
  save("scene_gt.json", gt.dump());
  expectOpenError("scene_gt.json", "im_id 0, instance 1: \"cam_t_m2c\" must be an array of 3");
}

TEST_F(BopErrors, MissingSceneCamera) {
  fs::remove(scene_ / "scene_camera.json");
  expectOpenError((scene_ / "scene_camera.json").string(), "does not exist");
}

TEST_F(BopErrors, NanPose) {
  json gt = load("scene_gt.json");
  gt["5"][0]["cam_R_m2c"][4] = "NAN_HERE";
  std::string text = gt.dump();
  text.replace(text.find("\"NAN_HERE\""), 10, "NaN");  // as Python's json.dump writes it
  save("scene_gt.json", text);
  expectOpenError("scene_gt.json", "invalid JSON");
}

TEST_F(BopErrors, InfiniteTranslation) {
  json gt = load("scene_gt.json");
  gt["5"][0]["cam_t_m2c"][0] = "INF_HERE";
  std::string text = gt.dump();
  text.replace(text.find("\"INF_HERE\""), 10, "1e999");
  save("scene_gt.json", text);
  expectOpenError("scene_gt.json", "invalid JSON");
}

TEST_F(BopErrors, NullInPose) {
  // What JavaScript's JSON.stringify makes of a NaN.
  json gt = load("scene_gt.json");
  gt["5"][2]["cam_t_m2c"][1] = nullptr;
  save("scene_gt.json", gt.dump());
  expectOpenError("scene_gt.json", "im_id 5, instance 2: \"cam_t_m2c\" must be an array of 3");
}

TEST_F(BopErrors, RotationThatIsNoRotation) {
  json gt = load("scene_gt.json");
  gt["0"][2]["cam_R_m2c"] = {1, 0, 0, 0, 2, 0, 0, 0, 1};
  save("scene_gt.json", gt.dump());
  expectOpenError("scene_gt.json", "not a rotation");
}

TEST_F(BopErrors, ObjectIdNotAnInteger) {
  json gt = load("scene_gt.json");
  gt["0"][0]["obj_id"] = "1";
  save("scene_gt.json", gt.dump());
  expectOpenError("scene_gt.json", "\"obj_id\" must be an integer");
}

TEST_F(BopErrors, GtInfoOfTheWrongLength) {
  json info = load("scene_gt_info.json");
  info["5"].erase(info["5"].begin());
  save("scene_gt_info.json", info.dump());
  expectOpenError("scene_gt_info.json", "im_id 5");
}

TEST_F(BopErrors, NotJsonAtAll) {
  save("scene_gt.json", "{\"0\": [");
  expectOpenError("scene_gt.json", "invalid JSON");
}

TEST_F(BopErrors, DepthOfAnotherSizeThanColour) {
  ASSERT_TRUE(cv::imwrite((scene_ / "depth" / "000005.png").string(),
                          cv::Mat(24, 32, CV_16U, cv::Scalar(5000))));
  const auto ds = openBopDataset(root_);  // images are checked when the view loads
  expectError([&] { ds->view(0, 1); }, "depth/000005.png", "is 32x24 but the colour image");
}

TEST_F(BopErrors, ImageTooSmallForCameraMatrix) {
  // Both images shrunk consistently, but cam_K's principal point (31.5, 23.5) is outside.
  ASSERT_TRUE(cv::imwrite((scene_ / "rgb" / "000000.png").string(),
                          cv::Mat(20, 30, CV_8UC3, cv::Scalar(1, 2, 3))));
  ASSERT_TRUE(cv::imwrite((scene_ / "depth" / "000000.png").string(),
                          cv::Mat(20, 30, CV_16U, cv::Scalar(5000))));
  fs::remove(root_ / "camera.json");  // else camera.json's 64x48 already tells
  const auto ds = openBopDataset(root_);
  expectError([&] { ds->view(0, 0); }, "rgb/000000.png", "principal point");
}

TEST_F(BopErrors, ImageOfAnotherSizeThanCameraJson) {
  ASSERT_TRUE(cv::imwrite((scene_ / "rgb" / "000000.png").string(),
                          cv::Mat(40, 60, CV_8UC3, cv::Scalar(1, 2, 3))));
  ASSERT_TRUE(cv::imwrite((scene_ / "depth" / "000000.png").string(),
                          cv::Mat(40, 60, CV_16U, cv::Scalar(5000))));
  const auto ds = openBopDataset(root_);
  expectError([&] { ds->view(0, 0); }, "rgb/000000.png", "camera.json says 64x48");
}

TEST_F(BopErrors, MaskOfAnotherSize) {
  ASSERT_TRUE(cv::imwrite((scene_ / "mask_visib" / "000005_000001.png").string(),
                          cv::Mat(10, 10, CV_8U, cv::Scalar(255))));
  const auto ds = openBopDataset(root_);
  expectError([&] { ds->view(0, 1); }, "mask_visib/000005_000001.png", "is 10x10");
}

// Finite but absurd: 1e308 mm passed every check before and reached the renderer.
TEST_F(BopErrors, TranslationFarBeyondAnyScene) {
  json gt = load("scene_gt.json");
  gt["5"][0]["cam_t_m2c"] = {1e308, 0.0, 500.0};
  save("scene_gt.json", gt.dump());
  expectOpenError("scene_gt.json",
                  "im_id 5, instance 0: \"cam_R_m2c\", \"cam_t_m2c\": the "
                  "translation of the pose is");
}

TEST_F(BopErrors, ColourImageGivenAsDepth) {
  // An 8-bit RGB PNG would be read as grey levels in depth units: a plausible-looking view.
  ASSERT_TRUE(cv::imwrite((scene_ / "depth" / "000005.png").string(),
                          cv::Mat(48, 64, CV_8UC3, cv::Scalar(90, 120, 200))));
  const auto ds = openBopDataset(root_);
  expectError([&] { ds->view(0, 1); }, "depth/000005.png",
              "depth must be a 16-bit single-channel PNG (BOP), found 8-bit 3-channel");
}

TEST_F(BopErrors, EightBitGreyDepthIsRefusedToo) {
  ASSERT_TRUE(cv::imwrite((scene_ / "depth" / "000005.png").string(),
                          cv::Mat(48, 64, CV_8U, cv::Scalar(90))));
  const auto ds = openBopDataset(root_);
  expectError([&] { ds->view(0, 1); }, "depth/000005.png", "found 8-bit 1-channel");
}

// A PNG whose header claims 100000 x 100000 pixels: OpenCV refuses it with an assertion of its
// own (cv::Exception), which used to reach the user raw.
TEST_F(BopErrors, ImageHeaderClaimingTenGigapixels) {
  const fs::path file = scene_ / "rgb" / "000005.png";
  std::string png = readTextFile(file);
  // IHDR: 8-byte signature, 4-byte length, "IHDR", then width and height (big endian), then
  // the rest of the chunk and its CRC over type + data.
  ASSERT_EQ(png.substr(12, 4), "IHDR");
  for (int k = 0; k < 2; ++k) {
    const std::uint32_t v = 100000;
    for (int b = 0; b < 4; ++b)
      png[std::size_t(16 + 4 * k + b)] = char((v >> (24 - 8 * b)) & 0xff);
  }
  std::uint32_t crc = 0xffffffffu;  // CRC-32 as PNG defines it
  for (std::size_t i = 12; i < 12 + 4 + 13; ++i) {
    crc ^= std::uint8_t(png[i]);
    for (int b = 0; b < 8; ++b)
      crc = (crc >> 1) ^ (0xedb88320u & (0u - (crc & 1u)));
  }
  crc ^= 0xffffffffu;
  for (int b = 0; b < 4; ++b)
    png[std::size_t(29 + b)] = char((crc >> (24 - 8 * b)) & 0xff);
  writeTextAtomically(file, png);
  const auto ds = openBopDataset(root_);
  expectError([&] { ds->view(0, 1); }, "rgb/000005.png", "cannot be decoded as an image");
}

TEST_F(BopErrors, ZeroGravityInTheSidecar) {
  const fs::path sidecar = root_ / "gtstudio_dataset.json";
  json j = json::parse(readTextFile(sidecar));
  j["gravity"] = {0.0, 0.0, 0.0};
  writeTextAtomically(sidecar, j.dump());
  expectOpenError("gtstudio_dataset.json", "\"gravity\": the direction is zero");
}

TEST_F(BopErrors, ImplausibleFocalLength) {
  json cam = load("scene_camera.json");
  cam["5"]["cam_K"] = {1e-30, 0, 31.5, 0, 1e-30, 23.5, 0, 0, 1};
  save("scene_camera.json", cam.dump());
  const auto ds = openBopDataset(root_);
  expectError([&] { ds->view(0, 1); }, "scene_camera.json", "im_id 5: \"cam_K\": focal lengths");
}

TEST_F(BopErrors, ModelsInfoWithBadDiameter) {
  json models = json::parse(readTextFile(root_ / "models" / "models_info.json"));
  models["2"]["diameter"] = json::array({1, 2});
  writeTextAtomically(root_ / "models" / "models_info.json", models.dump());
  expectOpenError("models_info.json", "\"diameter\" must be a number");
}

TEST(BopWriterErrors, NanPoseIsRefusedBeforeAnythingIsWritten) {
  auto d = test::makeBopTestData();
  d.views[0].instances[1].pose.translation().x() = std::nan("");
  const fs::path root = test::freshDir("bop_writer_nan");
  auto writer = makeBopWriter(root);
  try {
    writer->writeView(d.scene, d.views[0]);
    FAIL() << "a NaN pose must not be written";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("non-finite pose"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(root / "test"));
}

TEST_F(BopErrors, MissingFolder) {
  expectError([&] { openBopDataset(root_ / "nope"); }, "nope", "does not exist");
}

}  // namespace
}  // namespace gts
