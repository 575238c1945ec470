#!/usr/bin/env bash
# Quick-start command 2: installs what is missing, builds (release preset) and runs the whole
# test suite — core, e2e, GUI tests under xvfb-run, and the benchmarks (label bench) — then
# proves the layering with a build without the GUI.
set -euo pipefail
cd "$(dirname "$0")/.."
bash packaging/install-deps.sh
cmake --preset release
cmake --build --preset release
# GUI tests need an X server: one xvfb-run around the whole ctest run serves them all.
xvfb-run -a -s "-screen 0 1600x1000x24" ctest --preset release
# The layering check: core, CLI and core tests must build and pass without any Qt/VTK code of
# the project's own.
cmake --preset core-only
cmake --build --preset core-only
ctest --preset core-only -L core
