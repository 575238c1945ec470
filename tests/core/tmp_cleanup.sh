#!/usr/bin/env bash
# A passing core test process removes the folders it made (test_support.cpp); a failing one keeps
# them to be looked at. Before this, every test process left its folders under tests/tmp, and
# suite runs piled up gigabytes until a CI machine ran out of disk.
# Usage: tmp_cleanup.sh TEST_BINARY WORK
set -euo pipefail
bin="$1"
work="$2"
rm -rf "$work"
mkdir -p "$work"
# These tests write files into freshDir folders.
GTS_TEST_TMP="$work" "$bin" --gtest_filter='BadClouds.*' >"$work.log" 2>&1 ||
  { cat "$work.log"; echo "FAIL: the tests themselves failed" >&2; exit 1; }
grep -q "PASSED" "$work.log" || { cat "$work.log"; echo "FAIL: no test ran" >&2; exit 1; }
left="$(ls -A "$work")"
if [ -n "$left" ]; then
  echo "FAIL: a passing run left folders behind in $work:" >&2
  echo "$left" >&2
  exit 1
fi
# And a failing one keeps its folder, where the override said (so the check above looked in the
# right place).
if GTS_TEST_TMP="$work" "$bin" --gtest_also_run_disabled_tests \
    --gtest_filter='TmpCleanup.DISABLED_FailsAndKeepsItsFolder' >"$work.log" 2>&1; then
  cat "$work.log"; echo "FAIL: the test meant to fail passed" >&2; exit 1
fi
ls "$work"/kept_*/file.txt >/dev/null 2>&1 ||
  { cat "$work.log"; echo "FAIL: a failing run did not keep its folder in $work" >&2; exit 1; }
rm -rf "$work" "$work.log"
echo "ok: a passing run leaves nothing behind, a failing one keeps its folder"
