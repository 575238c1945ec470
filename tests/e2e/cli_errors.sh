#!/usr/bin/env bash
# Exit codes and messages: 0 ok, 1 failed (naming the file), 2 bad usage; no overwriting.
source "$(dirname "$0")/lib.sh"
expect_exit 0 "$CLI" --help
for sub in synth info convert diff; do
  expect_exit 0 "$CLI" "$sub" --help
done
expect_exit 2 "$CLI"
expect_exit 2 "$CLI" no-such-command
expect_exit 2 "$CLI" convert "$WORK" --to nonsense --out "$WORK/x"
expect_exit 2 "$CLI" synth
expect_exit 1 "$CLI" info "$WORK/does-not-exist"
expect_in "$WORK/err" "does-not-exist"
mkdir -p "$WORK/empty"
expect_exit 1 "$CLI" info "$WORK/empty"
expect_in "$WORK/err" "empty"

# An existing non-empty output folder is never overwritten without --force.
mkdir -p "$WORK/keep"
echo "precious" > "$WORK/keep/user-file.txt"
expect_exit 1 "$CLI" synth --preset small --out "$WORK/keep"
expect_in "$WORK/err" "--force"
expect_in "$WORK/keep/user-file.txt" "precious"

# A dataset with a broken annotation: the error names the file.
expect_exit 0 "$CLI" synth --preset small --out "$WORK/broken" --quiet
ann=$(find "$WORK/broken" -name 'cloud_*_object_*_0.txt' ! -name '*occlusion*' -print -quit)
[ -n "$ann" ] || fail "no annotation file written"
echo "1 2 3" > "$ann"
expect_exit 1 "$CLI" info "$WORK/broken"
expect_in "$WORK/err" "$(basename "$ann")"
echo "e2e errors: ok"
