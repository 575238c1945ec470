#!/usr/bin/env bash
# Installs the Debian package on a fresh Debian 12 root and uses it there, as a user would:
# debootstrap (minbase) into a folder, `apt-get install ./gtstudio_*.deb` inside it (apt fetches
# the dependencies), then gtstudio-cli --version, synth --preset small and info, and the GUI on
# the generated dataset under Xvfb with a screenshot. Run as root, after packaging/build-deb.sh.
# Usage: check-deb.sh [DEB] [ROOT_FOLDER] [SCREENSHOT.png]
set -euo pipefail
cd "$(dirname "$0")/.."
deb="${1:-$(ls -1 build/release/deb/gtstudio_*.deb 2>/dev/null | tail -1 || true)}"
root="${2:-/var/tmp/gtstudio-deb-root}"
shot="${3:-$PWD/build/release/deb/installed-gui.png}"
[ "$(id -u)" -eq 0 ] || { echo "check-deb: run as root (debootstrap, chroot)" >&2; exit 1; }
[ -n "$deb" ] && [ -f "$deb" ] || { echo "check-deb: no package $deb (run packaging/build-deb.sh)" >&2; exit 1; }
command -v debootstrap >/dev/null || apt-get install -y debootstrap
mirror=$(sed -n 's/^URIs: *\(http[^ ]*debian\)$/\1/p' /etc/apt/sources.list.d/debian.sources 2>/dev/null | head -1 || true)
mirror="${mirror:-http://deb.debian.org/debian}"

umount_all() { for m in dev/pts dev proc sys; do umount -l "$root/$m" 2>/dev/null || true; done; }
trap umount_all EXIT
if [ ! -x "$root/usr/bin/apt-get" ]; then
  rm -rf "$root"
  echo "check-deb: debootstrap bookworm into $root from $mirror" >&2
  debootstrap --variant=minbase bookworm "$root" "$mirror"
fi
mount -t proc proc "$root/proc"
mount -t sysfs sys "$root/sys"
mount --bind /dev "$root/dev"
mount --bind /dev/pts "$root/dev/pts"
in_root() { chroot "$root" env -i HOME=/root PATH=/usr/sbin:/usr/bin:/sbin:/bin LANG=C.UTF-8 "$@"; }

cp "$deb" "$root/tmp/"
name=$(basename "$deb")
echo "== apt-get install ./$name" >&2
in_root apt-get update -q
in_root env DEBIAN_FRONTEND=noninteractive apt-get install -y -q "./tmp/$name"
# Only to look at the GUI: an X server and a screenshot tool, not dependencies of the package.
in_root env DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends \
  xvfb xauth imagemagick
echo "== installed files" >&2
in_root dpkg -L gtstudio | grep -E 'bin/|\.desktop|\.svg|mime|metainfo|man1|slurm/'
echo "== gtstudio-cli --version" >&2
in_root gtstudio-cli --version
echo "== gtstudio-cli synth --preset small" >&2
in_root rm -rf /tmp/small
in_root gtstudio-cli synth --preset small --out /tmp/small --quiet
echo "== gtstudio-cli info" >&2
in_root gtstudio-cli info /tmp/small
echo "== man gtstudio-cli (first lines)" >&2
in_root sh -c 'zcat /usr/share/man/man1/gtstudio-cli.1.gz | head -5'
echo "== gtstudio under Xvfb" >&2
in_root xvfb-run -a -s "-screen 0 1600x1000x24" sh -c \
  'gtstudio /tmp/small --quit-after-ms 20000 & sleep 14; import -window root /tmp/installed-gui.png; wait'
cp "$root/tmp/installed-gui.png" "$shot"
echo "check-deb: the package installs and works on a fresh Debian 12 root; screenshot $shot" >&2
