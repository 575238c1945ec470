// Run only by tests/core/tmp_cleanup.sh, which checks that a failing test process keeps the
// folders it made: a test that fails on purpose cannot run in the suite itself.
#include <gtest/gtest.h>

#include <fstream>

#include "test_support.h"

TEST(TmpCleanup, DISABLED_FailsAndKeepsItsFolder) {
  std::ofstream(gts::test::freshDir("kept") / "file.txt") << "kept\n";
  FAIL() << "fails on purpose: its folder must stay";
}
