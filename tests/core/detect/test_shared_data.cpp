// The fixture CTest runs before the detector's tests (detect_shared_data, tests/CMakeLists.txt):
// it writes the shared small dataset and its models into $GTS_DETECT_SHARED, where every other
// test process reads them (detect_data.h). Disabled in the binary's own runs, which make their
// own: only the fixture runs it.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

#include "detect_data.h"
#include "gts/detect/models.h"
#include "gts/detect/training.h"

namespace fs = std::filesystem;
using namespace gts;

TEST(SharedDetectData, DISABLED_WrittenForTheOtherTestProcesses) {
  const char* root = std::getenv("GTS_DETECT_SHARED");
  ASSERT_TRUE(root && *root) << "GTS_DETECT_SHARED is not set";
  const fs::path dir(root);
  fs::remove_all(dir);  // an earlier run's, whatever state it was left in
  fs::create_directories(dir / "dataset");
  NullProgress progress;
  synthesizeDataset(test::smallDetectOptions(), dir / "dataset", progress);
  const auto d = openDataset(dir / "dataset");
  const detect::TrainingRun run = detect::trainModels(*d, {}, progress);
  detect::writeModelSet(run.models, dir / "models", false);
  // Read back the way the other processes read them: the fixture's, current for its dataset.
  EXPECT_EQ(test::smallDetectDataset(), dir / "dataset");
  const detect::ModelSet& shared = test::smallDetectModels();
  ASSERT_EQ(shared.objects.size(), run.models.objects.size());
  EXPECT_EQ(shared.inputHash, run.models.inputHash);
  for (size_t i = 0; i < shared.objects.size(); ++i)
    EXPECT_EQ(shared.objects[i].cloud.size(), run.models.objects[i].cloud.size());
}
