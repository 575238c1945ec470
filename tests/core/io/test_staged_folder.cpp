// Output folders built beside their place and swapped in when complete (gts/io/staged_folder.h),
// and the two writers of whole datasets that use them (convert; synth has its own test).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>

#include "gts/common/error.h"
#include "gts/common/progress.h"
#include "gts/io/atomic_file.h"
#include "gts/io/convert.h"
#include "gts/io/open_dataset.h"
#include "gts/io/staged_folder.h"
#include "test_support.h"
#include "test_willow_data.h"

namespace fs = std::filesystem;

namespace gts {
namespace {

std::vector<std::string> siblingsOf(const fs::path& out) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(out.parent_path()))
    if (e.path().filename() != out.filename()) names.push_back(e.path().filename().string());
  return names;
}

// The pid of a process that has ended (a child that exited at once and was reaped).
long deadPid() {
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  int status = 0;
  ::waitpid(child, &status, 0);
  return long(child);
}

TEST(StagedFolder, CommitsIntoANewFolderAndLeavesNothingBeside) {
  const fs::path out = test::freshDir("staged") / "out";
  {
    StagedFolder staged(out, false, "convert");
    EXPECT_FALSE(fs::exists(out));
    writeTextAtomically(staged.path() / "a.txt", "a");
    staged.commit();
  }
  EXPECT_EQ(readTextFile(out / "a.txt"), "a");
  EXPECT_TRUE(siblingsOf(out).empty());
}

TEST(StagedFolder, ForceKeepsTheOldContentUntilTheNewIsComplete) {
  const fs::path out = test::freshDir("staged") / "out";
  writeTextAtomically(out / "old.txt", "old");
  EXPECT_THROW(StagedFolder(out, false, "convert"), Error);  // not empty, not forced
  {
    StagedFolder staged(out, true, "convert");
    writeTextAtomically(staged.path() / "new.txt", "new");
    EXPECT_EQ(readTextFile(out / "old.txt"), "old");  // still there while the new one is built
    // no commit: a failed or cancelled run
  }
  EXPECT_EQ(readTextFile(out / "old.txt"), "old");
  EXPECT_FALSE(fs::exists(out / "new.txt"));
  EXPECT_TRUE(siblingsOf(out).empty());
  {
    StagedFolder staged(out, true, "convert");
    writeTextAtomically(staged.path() / "new.txt", "new");
    staged.commit();
  }
  EXPECT_FALSE(fs::exists(out / "old.txt"));
  EXPECT_EQ(readTextFile(out / "new.txt"), "new");
  EXPECT_TRUE(siblingsOf(out).empty());
}

TEST(StagedFolder, CleansUpAfterKilledRunsAndSaysSo) {
  const fs::path dir = test::freshDir("staged");
  const fs::path out = dir / "out";
  const long dead = deadPid();
  const fs::path stale = dir / (".out.export-" + std::to_string(dead) + "-0");
  writeTextAtomically(stale / "half.txt", "half");
  // A run of this (living) process is not stale.
  const fs::path alive = dir / (".out.synth-" + std::to_string(::getpid()) + "-99");
  fs::create_directories(alive);
  // Another dataset's working folder is not ours.
  const fs::path other = dir / (".outer.export-" + std::to_string(dead) + "-0");
  fs::create_directories(other);
  StagedFolder staged(out, false, "convert");
  EXPECT_FALSE(fs::exists(stale));
  EXPECT_TRUE(fs::exists(alive));
  EXPECT_TRUE(fs::exists(other));
  ASSERT_EQ(staged.notes().size(), 1u);
  EXPECT_NE(staged.notes()[0].find(stale.filename().string()), std::string::npos);
  EXPECT_NE(staged.notes()[0].find("killed"), std::string::npos);
}

TEST(StagedFolder, PutsBackWhatAForcedRunKilledBetweenItsRenamesMovedAside) {
  const fs::path dir = test::freshDir("staged");
  const fs::path out = dir / "out";
  const long dead = deadPid();
  // Killed after "out" became ".out.previous-PID-N" and before the new one was renamed in.
  writeTextAtomically(dir / (".out.previous-" + std::to_string(dead) + "-3") / "old.txt", "old");
  writeTextAtomically(dir / (".out.convert-" + std::to_string(dead) + "-2") / "new.txt", "new");
  StagedFolder staged(out, true, "convert");
  EXPECT_EQ(readTextFile(out / "old.txt"), "old");
  EXPECT_EQ(staged.notes().size(), 2u);
  staged.commit();
  EXPECT_EQ(siblingsOf(out).size(), 0u);
}

TEST(StagedFolder, SyncSkipsFilesInsideAWorkingFolderOnly) {
  const fs::path dir = test::freshDir("staged");
  StagedFolder staged(dir / "out", false, "convert");
  EXPECT_TRUE(insideStagedFolder(staged.path() / "x" / "y.txt"));
  EXPECT_FALSE(insideStagedFolder(dir / "out" / "y.txt"));
  EXPECT_FALSE(insideStagedFolder(staged.path().parent_path() / "z.txt"));
}

// A read error in the source half way: a forced convert onto an existing dataset used to have
// emptied it first.
TEST(ConvertStaging, AFailedForcedConvertLeavesTheOldOutputIntact) {
  const fs::path src = test::freshDir("convert_src");
  test::writeWillowFixture(test::makeWillowFixture(), src);
  const fs::path out = test::freshDir("convert_out") / "out";
  writeTextAtomically(out / "precious.txt", "keep me");
  // The last view's cloud is truncated after opening.
  const auto ds = openDataset(src);
  const fs::path cloud = ds->scenes().back().views.back().cloud;
  fs::resize_file(cloud, fs::file_size(cloud) / 2);
  NullProgress quiet;
  EXPECT_THROW(convertDataset(*ds, DatasetFormat::Bop, out, WriterOptions{true}, quiet), Error);
  EXPECT_EQ(readTextFile(out / "precious.txt"), "keep me");
  EXPECT_TRUE(siblingsOf(out).empty());
}

TEST(ConvertStaging, ACancelledConvertWritesNothingUnderTheName) {
  const fs::path src = test::freshDir("convert_src");
  test::writeWillowFixture(test::makeWillowFixture(), src);
  const fs::path out = test::freshDir("convert_out") / "out";
  const auto ds = openDataset(src);
  struct CancelAfter : ProgressSink {
    int left = 3;
    void report(double, const std::string&) override { --left; }
    bool cancelled() const override { return left <= 0; }
  } progress;
  EXPECT_THROW(convertDataset(*ds, DatasetFormat::Willow, out, {}, progress), Cancelled);
  EXPECT_FALSE(fs::exists(out));
  EXPECT_TRUE(siblingsOf(out).empty());
}

}  // namespace
}  // namespace gts
