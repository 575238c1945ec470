#!/usr/bin/env bash
# Installs, from Debian 12's archive, everything GT Studio needs to build, test and run.
# Idempotent: when every package is already present it does nothing (not even apt-get update).
set -euo pipefail

packages=(
  build-essential cmake ninja-build ccache pkg-config git
  qtbase5-dev libqt5opengl5-dev libqt5svg5-dev libqt5charts5-dev qttools5-dev-tools
  libvtk9-dev libvtk9-qt-dev
  libpcl-dev
  libopencv-dev
  libeigen3-dev
  libembree-dev
  nlohmann-json3-dev
  libcli11-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libtbb-dev
  libnanoflann-dev
  libbullet-dev libbullet-extras-dev
  parallel
  slurm-wlm munge
  liblinear-dev
  clang libclang-rt-14-dev llvm
  xvfb xauth imagemagick
  help2man desktop-file-utils appstream libxml2-utils dpkg-dev
  fonts-dejavu-core
  locales
)

# The tests run readers, writers and the GUI under a comma-decimal locale (de_DE.UTF-8), which
# Debian has only once it is generated.
ensure_test_locale() {
  if locale -a 2>/dev/null | grep -qi '^de_DE\.utf-\?8$'; then return 0; fi
  if [ "$(id -u)" -ne 0 ] && ! command -v sudo >/dev/null 2>&1; then
    echo "install-deps: the de_DE.UTF-8 locale is missing; run this script as root" >&2
    return 1
  fi
  local run=""
  [ "$(id -u)" -ne 0 ] && run=sudo
  echo "install-deps: generating the de_DE.UTF-8 locale for the tests" >&2
  $run localedef -i de_DE -f UTF-8 de_DE.UTF-8
}

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present" >&2
  ensure_test_locale
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then
  if command -v sudo >/dev/null 2>&1; then SUDO=sudo; else
    echo "install-deps: missing packages (${missing[*]}); run this script as root" >&2
    exit 1
  fi
fi

echo "install-deps: installing ${#missing[@]} packages: ${missing[*]}" >&2
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -q
$SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
ensure_test_locale
