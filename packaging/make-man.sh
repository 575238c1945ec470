#!/usr/bin/env bash
# Writes the man pages gtstudio.1.gz and gtstudio-cli.1.gz from the programs' own --help (help2man),
# so they say what the programs do; gtstudio-cli's page gains one section per subcommand, from
# that subcommand's --help. Usage: make-man.sh BIN_DIR OUT_DIR
set -euo pipefail
bin="$1"
out="$2"
mkdir -p "$out"
command -v help2man >/dev/null || { echo "make-man: help2man is not installed" >&2; exit 1; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# The subcommands are the lines under "Subcommands:" of the top-level help.
{
  echo "[SUBCOMMANDS]"
  "$bin/gtstudio-cli" --help | awk '/^[Ss]ubcommands:/ { on = 1; next } on && /^  [a-z]/ { print $1 }' |
    while read -r sub; do
      echo ".SS $sub"
      echo ".nf"
      "$bin/gtstudio-cli" "$sub" --help | sed -e 's/\\/\\e/g' -e 's/^\./\\\&./'
      echo ".fi"
    done
  cat <<'TXT'
[EXIT STATUS]
0 success; 1 failure (the message names the file and the problem); 2 bad usage; 3 the run
completed and wrote its output, but some instances could not be computed.
[SEE ALSO]
.BR gtstudio (1)
TXT
} > "$work/cli.h2m"
help2man --no-info --section 1 --name "batch jobs of GT Studio: datasets, visibility, detection, evaluation, export" \
  --include "$work/cli.h2m" --output "$work/gtstudio-cli.1" "$bin/gtstudio-cli"
# Compressed without a time stamp, as Debian's policy has them: the same page, the same bytes.
gzip -n -9 -c "$work/gtstudio-cli.1" > "$out/gtstudio-cli.1.gz"

cat > "$work/gui.h2m" <<'TXT'
[FILES]
~/.local/share/gtstudio/demo  the demo dataset opened when no path is given
.br
~/.local/share/gtstudio/autosave  unsaved corrections, offered again after a crash
[SEE ALSO]
.BR gtstudio-cli (1)
TXT
# The GUI parses its options inside a Qt application: the offscreen platform needs no display.
QT_QPA_PLATFORM=offscreen help2man --no-info --section 1 \
  --name "inspect detections and correct the ground truth of RGB-D datasets" \
  --include "$work/gui.h2m" --output "$work/gtstudio.1" "$bin/gtstudio"
gzip -n -9 -c "$work/gtstudio.1" > "$out/gtstudio.1.gz"
