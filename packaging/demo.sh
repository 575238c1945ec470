#!/usr/bin/env bash
# Quick-start command 1: installs what is missing, builds (release), generates the demo dataset
# on first run and opens GT Studio on it. Without a display it says so and runs the same demo
# headless through the CLI.
set -euo pipefail
cd "$(dirname "$0")/.."
bash packaging/install-deps.sh
cmake --preset release
cmake --build --preset release --target gtstudio gtstudio-cli
bin=build/release/app
demo="${XDG_DATA_HOME:-$HOME/.local/share}/gtstudio/demo"
if [ ! -f "$demo/gtstudio_dataset.json" ]; then
  echo "Generating the demo dataset in $demo (first run) ..." >&2
  "$bin/gtstudio-cli" synth --preset demo --out "$demo" --force
fi
if [ -z "${DISPLAY:-}" ] && [ -z "${WAYLAND_DISPLAY:-}" ]; then
  echo "No display: showing the demo dataset through the CLI instead of the GUI." >&2
  "$bin/gtstudio-cli" info "$demo" --scenes
  exit 0
fi
exec "$bin/gtstudio" "$demo"
