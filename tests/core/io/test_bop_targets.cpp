// BOP test targets: the images they name, each once, and one gts::Error naming the file and the
// entry for each kind of bad input.
#include <gtest/gtest.h>

#include <fstream>

#include "gts/common/error.h"
#include "gts/io/bop_results.h"
#include "test_support.h"

namespace gts {
namespace {

namespace fs = std::filesystem;

fs::path write(const fs::path& dir, const char* name, const std::string& text) {
  const fs::path p = dir / name;
  std::ofstream(p, std::ios::binary) << text;
  return p;
}

TEST(BopTargets, TheViewsTheyNameAscendingAndOnce) {
  const fs::path dir = test::freshDir("bop_targets");
  // Two objects of image 3 are two targets of one view; ids written as 2.0 by some scripts.
  const fs::path file = write(dir, "test_targets_bop19.json",
                              R"([{"im_id": 3, "inst_count": 1, "obj_id": 5, "scene_id": 2},
                                  {"im_id": 3, "inst_count": 2, "obj_id": 1, "scene_id": 2},
                                  {"im_id": 0, "inst_count": 1, "obj_id": 1, "scene_id": 2.0},
                                  {"im_id": 7, "inst_count": 1, "obj_id": 1, "scene_id": 1}])");
  const auto views = readBopTargetViews(file);
  const std::vector<HypothesisSet::ViewKey> expected{{1, 7}, {2, 0}, {2, 3}};
  EXPECT_EQ(views, expected);
  EXPECT_TRUE(readBopTargetViews(write(dir, "empty.json", "[]")).empty());
}

TEST(BopTargets, BadFilesNameTheFileAndTheEntry) {
  const fs::path dir = test::freshDir("bop_targets_bad");
  auto message = [&](const char* name, const std::string& text) {
    try {
      readBopTargetViews(write(dir, name, text));
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  std::string m = message("object.json", R"({"im_id": 1})");
  EXPECT_NE(m.find("object.json"), std::string::npos) << m;
  EXPECT_NE(m.find("list of targets"), std::string::npos) << m;
  m = message("text_id.json", R"([{"scene_id": 1, "im_id": 0, "obj_id": 1},
                                  {"scene_id": 1, "im_id": "x", "obj_id": 1}])");
  EXPECT_NE(m.find("text_id.json"), std::string::npos) << m;
  EXPECT_NE(m.find("target 1"), std::string::npos) << m;
  EXPECT_NE(m.find("im_id"), std::string::npos) << m;
  m = message("no_scene.json", R"([{"im_id": 0, "obj_id": 1}])");
  EXPECT_NE(m.find("\"scene_id\" is missing"), std::string::npos) << m;
  m = message("negative.json", R"([{"scene_id": -1, "im_id": 0, "obj_id": 1}])");
  EXPECT_NE(m.find("must not be negative"), std::string::npos) << m;
  m = message("broken.json", "[{");
  EXPECT_NE(m.find("broken.json"), std::string::npos) << m;
  EXPECT_THROW(readBopTargetViews(dir / "absent.json"), Error);
}

}  // namespace
}  // namespace gts
