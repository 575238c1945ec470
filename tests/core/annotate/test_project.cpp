// Project files: round trip with paths relative to the project, and clear errors.
#include <gtest/gtest.h>

#include <fstream>

#include "gts/annotate/project.h"
#include "gts/common/error.h"
#include "test_support.h"

namespace fs = std::filesystem;

namespace gts {
namespace {

TEST(Project, RoundTripsAndStoresPathsRelativeToTheProject) {
  const fs::path dir = test::freshDir("project");
  fs::create_directories(dir / "data" / "willow");
  Project p;
  p.dataset = dir / "data" / "willow";
  p.resultFiles = {dir / "results" / "det.csv"};
  p.scoreThreshold = 0.25;
  p.modelsFolder = dir / "models";
  p.sceneIndex = 3;
  p.viewIndex = 7;
  writeProject(dir / "work.gtsproj", p);
  std::ifstream in(dir / "work.gtsproj");
  const std::string text((std::istreambuf_iterator<char>(in)), {});
  EXPECT_NE(text.find("\"data/willow\""), std::string::npos) << text;

  // Moving the folder keeps the project working.
  const fs::path moved = test::freshDir("project_moved");
  fs::remove_all(moved);
  fs::rename(dir, moved);
  const Project q = readProject(moved / "work.gtsproj");
  EXPECT_EQ(q.dataset, moved / "data" / "willow");
  ASSERT_EQ(q.resultFiles.size(), 1u);
  EXPECT_EQ(q.resultFiles[0], moved / "results" / "det.csv");
  EXPECT_EQ(q.scoreThreshold, 0.25);
  EXPECT_EQ(q.modelsFolder, moved / "models");
  EXPECT_EQ(q.sceneIndex, 3);
  EXPECT_EQ(q.viewIndex, 7);
}

TEST(Project, BadFilesGiveErrorsNamingThem) {
  const fs::path dir = test::freshDir("project_bad");
  auto expectError = [&](const std::string& name, const std::string& content,
                         const std::string& problem) {
    const fs::path f = dir / name;
    std::ofstream(f) << content;
    try {
      readProject(f);
      FAIL() << name << ": no error";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(problem), std::string::npos) << e.what();
    }
  };
  expectError("not_json.gtsproj", "{ this is not json", "invalid project file");
  expectError("other.gtsproj", R"({"format": "something"})", "not a GT Studio project");
  expectError("future.gtsproj", R"({"format": "gtstudio-project", "version": 99, "dataset": "x"})",
              "version 99");
  expectError("types.gtsproj", R"({"format": "gtstudio-project", "version": 1, "dataset": 5})",
              "invalid project file");
  EXPECT_THROW(readProject(dir / "missing.gtsproj"), Error);
}

}  // namespace
}  // namespace gts
