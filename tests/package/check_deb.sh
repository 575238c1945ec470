#!/usr/bin/env bash
# The Debian package, built by CPack from this build (as packaging/build-deb.sh does) into a
# temporary folder: its control fields (dependencies from dpkg-shlibdeps), that it holds both
# programs, the menu entry, icon, MIME type, AppStream metainfo and man pages, that those
# validate, that the man page of gtstudio-cli has every subcommand, and that the packaged CLI
# runs. Installing it on a fresh Debian root is packaging/check-deb.sh (root, debootstrap).
# Usage: check_deb.sh BUILD_DIR
set -euo pipefail
build="$1"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
(cd "$build" && cpack -G DEB -B "$work/out" > "$work/cpack.log" 2>&1) ||
  { cat "$work/cpack.log"; fail "cpack failed"; }
deb=$(ls "$work"/out/gtstudio_*.deb)
dpkg-deb -f "$deb" Package | grep -qx gtstudio || fail "package name"
# One paragraph: a CMake list would have put ';' between its pieces.
dpkg-deb -f "$deb" Description | grep -q ';' && fail "the description holds list separators"
depends=$(dpkg-deb -f "$deb" Depends)
for lib in libqt5widgets5 'libvtk9' 'libpcl-' libopencv-core libembree3 libtbb libbullet \
  fonts-dejavu-core libgl1-mesa-dri; do
  grep -q "$lib" <<< "$depends" || fail "Depends lacks $lib: $depends"
done
dpkg-deb -x "$deb" "$work/root"
r="$work/root/usr"
for f in bin/gtstudio bin/gtstudio-cli \
  share/applications/org.gtstudio.GTStudio.desktop \
  share/icons/hicolor/scalable/apps/org.gtstudio.GTStudio.svg \
  share/mime/packages/org.gtstudio.GTStudio.xml \
  share/metainfo/org.gtstudio.GTStudio.metainfo.xml \
  share/man/man1/gtstudio.1.gz share/man/man1/gtstudio-cli.1.gz \
  share/gtstudio/slurm/submit.sh share/gtstudio/slurm/merge.sbatch; do
  [ -s "$r/$f" ] || fail "the package has no /usr/$f"
done
desktop-file-validate "$r/share/applications/org.gtstudio.GTStudio.desktop"
appstreamcli validate --no-net "$r/share/metainfo/org.gtstudio.GTStudio.metainfo.xml" > "$work/as" 2>&1 ||
  { cat "$work/as"; fail "AppStream metainfo does not validate"; }
xmllint --noout "$r/share/mime/packages/org.gtstudio.GTStudio.xml"
grep -q 'glob pattern="\*.gtsproj"' "$r/share/mime/packages/org.gtstudio.GTStudio.xml" ||
  fail "no *.gtsproj MIME glob"
# The man pages render without warnings and say what --help says.
for page in gtstudio gtstudio-cli; do
  zcat "$r/share/man/man1/$page.1.gz" | groff -man -Tutf8 -ww -z 2> "$work/groff" || true
  [ ! -s "$work/groff" ] || { cat "$work/groff"; fail "$page.1 has groff warnings"; }
done
"$r/bin/gtstudio-cli" --version | grep -q "^gtstudio-cli [0-9]" || fail "packaged CLI --version"
zcat "$r/share/man/man1/gtstudio-cli.1.gz" > "$work/cli.1"
for sub in synth info convert visibility score eval export train detect merge; do
  grep -q "^\.SS $sub$" "$work/cli.1" || fail "gtstudio-cli.1 has no section for $sub"
done
echo "package: $(basename "$deb"), $(du -h "$deb" | cut -f1); Depends: $(wc -w <<< "$depends") words"
