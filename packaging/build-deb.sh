#!/usr/bin/env bash
# Builds the Debian package build/release/deb/gtstudio_VERSION_ARCH.deb: the release build of
# gtstudio and gtstudio-cli with their menu entry, icon, MIME type, AppStream metainfo and man
# pages; runtime dependencies from dpkg-shlibdeps. Installs what is missing first.
# Install it with: sudo apt-get install ./build/release/deb/gtstudio_*.deb
set -euo pipefail
cd "$(dirname "$0")/.."
bash packaging/install-deps.sh
export CCACHE_BASEDIR="$PWD" CCACHE_NOHASHDIR=1
cmake --preset release
cmake --build --preset release --target gtstudio gtstudio-cli gts_man_pages
(cd build/release && cpack -G DEB -B "$PWD/deb")
ls -1 "$PWD"/build/release/deb/gtstudio_*.deb
