#!/usr/bin/env bash
# Quick-start command 2 (and exactly what CI runs): installs what is missing, then
#  1. builds the release preset and runs the whole test suite - core, e2e, GUI tests under
#     xvfb-run, and the benchmarks (label bench);
#  2. builds without the GUI under AddressSanitizer + UBSan and runs the core and e2e tests
#     there (not the kill trials, which stage 1 runs): this also proves the layering (core, CLI
#     and core tests need no Qt/VTK code of ours);
#  3. builds the threaded core tests and the GUI tests under ThreadSanitizer and runs them (not
#     the tests that only check the content of a whole generated dataset or export, each over a
#     minute under TSan, whose threaded code the other export and synth tests run too);
#  4. builds the libFuzzer harnesses of every parser (clang, ASan + UBSan) and runs each for
#     GTS_FUZZ_SECONDS (30) on its committed seed corpus.
# GTS_TEST_STAGES (default "release asan tsan fuzz") picks stages for a local run.
# Disk: the three builds take about 7 GB together. The sanitizer presets keep only line tables
# (-g1), which is what a sanitizer's report needs, not full debug info (each GUI test binary was
# 170 MB under TSan); passing tests remove their temporary folders.
set -euo pipefail
cd "$(dirname "$0")/.."
bash packaging/install-deps.sh
# Object files are cached by content, whatever folder the clone is in.
export CCACHE_BASEDIR="$PWD" CCACHE_NOHASHDIR=1 CCACHE_MAXSIZE="${CCACHE_MAXSIZE:-10G}"
stages="${GTS_TEST_STAGES:-release asan tsan fuzz}"
xvfb() { xvfb-run -a -s "-screen 0 1600x1000x24" "$@"; }
stage() {  # stage NAME: prints what runs and how long the stage took
  echo "=== test.sh: $1 ($(date -u +%H:%M:%S), $(df -h --output=avail . | tail -1 | tr -d ' ') free)" >&2
}
for s in $stages; do
  case "$s" in
    release)
      stage "release build and the whole suite"
      cmake --preset release
      cmake --build --preset release
      # GUI tests need an X server: one xvfb-run around the whole ctest run serves them all.
      xvfb ctest --preset release
      ;;
    asan)
      stage "ASan + UBSan: core and e2e tests, built without the GUI"
      cmake --preset asan
      cmake --build --preset asan
      ctest --preset asan
      ;;
    tsan)
      stage "TSan: threaded core tests and GUI tests"
      cmake --preset tsan
      cmake --build --preset tsan
      xvfb ctest --preset tsan
      ;;
    fuzz)
      stage "libFuzzer harnesses (ASan + UBSan), ${GTS_FUZZ_SECONDS:-30} s each"
      cmake --preset fuzz -DGTS_FUZZ_SECONDS="${GTS_FUZZ_SECONDS:-30}"
      cmake --build --preset fuzz
      ctest --preset fuzz
      ;;
    *) echo "test.sh: unknown stage '$s'" >&2; exit 2 ;;
  esac
done
stage "done"
