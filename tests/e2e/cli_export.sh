#!/usr/bin/env bash
# gtstudio-cli export: synth small -> visibility -> export; every exported folder opens with the
# counts the export printed, willow/ and bop/ hold the same ground truth, a non-empty output is
# refused and --force replaces it, a project's corrections show in the change summary, and the
# ground truth scored against willow-vis/ turns the fully occluded objects into false positives.
source "$(dirname "$0")/lib.sh"
D="$WORK/small"
E="$WORK/export"
expect_exit 0 "$CLI" synth --preset small --out "$D" --quiet
expect_exit 0 "$CLI" visibility "$D" --quiet
before=$(find "$D" -type f -printf '%p %s %T@\n' | sort | md5sum)

expect_exit 0 "$CLI" export "$D" --out "$E" --quiet
cat "$WORK/out"
counts=$(sed -nE 's/^label sets: original=([0-9]+) vis=([0-9]+) twenty=([0-9]+).*/\1 \2 \3/p' \
  "$WORK/out")
read -r orig vis twenty <<< "$counts"
[ -n "$twenty" ] || fail "no label-set counts printed"
[ "$orig" -gt "$vis" ] && [ "$vis" -gt "$twenty" ] ||
  fail "expected original > vis > twenty, got $orig $vis $twenty"
for f in willow willow-vis willow-20 bop changes.md changes.csv; do
  [ -e "$E/$f" ] || fail "$E/$f not written"
done
ls -a "$WORK" | grep -q '\.export\.export-' && fail "working folder left beside the output"

check_info() {  # check_info FOLDER FORMAT INSTANCES
  expect_exit 0 "$CLI" info "$E/$1"
  expect_in "$WORK/out" "format:    $2"
  expect_in "$WORK/out" "instances: $3 ($3 with visible fraction)"
}
check_info willow willow "$orig"
check_info willow-vis willow "$vis"
expect_in "$WORK/out" "fully_occluded=0"
check_info willow-20 willow "$twenty"
expect_in "$WORK/out" "fully_occluded=0"
check_info bop bop "$orig"
expect_exit 0 "$CLI" diff "$E/willow" "$E/bop"
expect_in "$WORK/out" "equal: 12 views, $orig instances"
[ "$(find "$D" -type f -printf '%p %s %T@\n' | sort | md5sum)" = "$before" ] ||
  fail "the source dataset was changed"

# A non-empty output folder is refused, naming it; --force replaces it.
expect_exit 1 "$CLI" export "$D" --out "$E" --quiet
expect_in "$WORK/err" "$E"
expect_in "$WORK/err" "not empty"
touch "$E/stale.txt"
expect_exit 0 "$CLI" export "$D" --out "$E" --force --format willow --quiet
[ ! -e "$E/stale.txt" ] && [ ! -e "$E/bop" ] && [ -d "$E/willow-20" ] ||
  fail "--force --format willow must replace the folder with the willow sets only"
expect_exit 2 "$CLI" export "$D" --out "$WORK/x" --format png

# A project: one instance of view 0 relabelled fully occluded by hand, one of view 1 removed.
read -r o0 k0 <<< "$(pick_instance "$D" 1 0)"
read -r o1 k1 <<< "$(pick_instance "$D" 1 1)"
[ -n "$k0" ] && [ -n "$k1" ] || fail "no instance to correct"
P="$WORK/corrected.gtsproj"
correction_project "$P" "$D" "1 0 $o0 $k0" "1 1 $o1 $k1"
C="$WORK/corrected"
expect_exit 0 "$CLI" export "$D" --out "$C" --project "$P" --quiet
cat "$WORK/out"
# Both corrected instances were in every label set; now one is gone and one fully occluded.
expect_in "$WORK/out" "label sets: original=$((orig - 1)) vis=$((vis - 2)) twenty=$((twenty - 2))"
expect_in "$WORK/out" "manual 1,"
expect_in "$WORK/out" "removed 1"
expect_in "$C/changes.csv" "1,0,$o0,$k0,label,"
expect_in "$C/changes.csv" "behind the box"
expect_in "$C/changes.csv" "1,1,$o1,$k1,removed,"
expect_in "$C/changes.md" "| **total** |"
expect_exit 1 "$CLI" export "$WORK/export/willow" --out "$WORK/y" --project "$P" --quiet
expect_in "$WORK/err" "corrected.gtsproj"

# The whole ground truth as results, scored on willow-vis/ with its own (original) labels: the
# fully occluded objects are gone from it, so their detections are the false positives.
R="$WORK/results.csv"
gt_as_results "$E"/willow "$R"
expect_exit 0 "$CLI" score "$E/willow-vis" --results "$R" --quiet
cat "$WORK/out"
expect_row "$WORK/out" original "\$3 == $((orig - vis)) && \$4 == 0" \
  "willow-vis: expected $((orig - vis)) false positives and no misses"
echo "e2e export: ok"
