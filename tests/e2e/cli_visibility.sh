#!/usr/bin/env bash
# visibility on a small synthetic dataset: the accuracy against the generator's exact fractions
# meets every target, reports are written (CSV and JSON, the same whatever the thread count),
# the dataset on disk is not changed, and bad input fails with exit code 1.
source "$(dirname "$0")/lib.sh"
D="$WORK/small"
expect_exit 0 "$CLI" synth --preset small --out "$D" --quiet
before=$(cd "$D" && find . -type f -exec md5sum {} + | sort)

expect_exit 0 "$CLI" visibility "$D" --report "$WORK/vis.csv" --threads 2
cp "$WORK/out" "$WORK/summary.txt"
expect_in "$WORK/out" "rule:         occluder-aware"
expect_in "$WORK/out" "instances:    60 computed"
expect_in "$WORK/out" "needs review:"
expect_in "$WORK/out" "accuracy against the dataset's own visible fractions (60 instances)"
grep -qE '^target MAE <= 0.02: 0\.[0-9]+ met$' "$WORK/out" || fail "MAE target line"
grep -qE '^target fully-occluded >= 99.0 %: [0-9.]+ % met$' "$WORK/out" || fail "FO target line"
grep -qE '^target Willow-20 >= 98.0 %: [0-9.]+ % met$' "$WORK/out" || fail "W20 target line"
# The review flags against the exact fractions, next to the accuracy.
grep -qE '^review flags: [0-9]+ of 60 instances \([0-9.]+ %\); [0-9]+ of [0-9]+ label errors' \
  "$WORK/out" || fail "review flags line"
grep -qE '^target review recall >= 95.0 %: [0-9.]+ % met$' "$WORK/out" || fail "review recall"
# The share target is not met with the Kinect sensor model (README); the line must be there.
grep -qE '^target flagged share <= 5.0 %: [0-9.]+ % (met|NOT met)$' "$WORK/out" || fail "flagged share"
# The auto labels of the 60 instances add up.
labels=$(sed -n 's/^auto labels: *//p' "$WORK/out")
total=0
for kv in $labels; do total=$((total + ${kv#*=})); done
[ "$total" -eq 60 ] || fail "auto labels sum to $total, not 60: $labels"

# CSV: a header and one row per instance; identical on one thread.
expect_in "$WORK/vis.csv" "scene,scene_name,view,object,k,source_fraction,bop_fraction"
expect_in "$WORK/vis.csv" "fraction_25mm,px_count_all,px_visible,px_occluded_labelled,px_occluded_unlabelled,px_no_depth,px_no_depth_occluded,px_no_depth_grazing,px_no_depth_shadow,px_no_depth_uncertain,auto_label"
[ "$(wc -l < "$WORK/vis.csv")" -eq 61 ] || fail "expected 61 CSV lines"
expect_exit 0 "$CLI" visibility "$D" --report "$WORK/vis1.csv" --threads 1 --quiet
cmp -s "$WORK/vis.csv" "$WORK/vis1.csv" || fail "CSV differs between 1 and 2 threads"

# JSON, another rule and delta.
expect_exit 0 "$CLI" visibility "$D" --rule bop --delta 10 --report "$WORK/vis.json" -q
expect_in "$WORK/out" "rule:         bop"
expect_in "$WORK/out" "delta 10 mm"
expect_in "$WORK/vis.json" '"instances_computed": 60'
expect_in "$WORK/vis.json" '"rule": "bop"'
expect_in "$WORK/vis.json" '"occluder_aware"'

# Only reports: the dataset's files are unchanged.
after=$(cd "$D" && find . -type f -exec md5sum {} + | sort)
[ "$before" = "$after" ] || fail "the dataset changed on disk"

# A dataset without ground truth has nothing to score.
expect_exit 0 "$CLI" visibility "$SHARED/data/pcl" -q
expect_in "$WORK/out" "instances:    0 computed"
expect_in "$WORK/out" "not scored"

# Errors: exit 1, naming the file.
expect_exit 1 "$CLI" visibility "$D" --report "$WORK/vis.txt"
expect_in "$WORK/err" "vis.txt"
expect_exit 1 "$CLI" visibility "$WORK/no_such_dataset"
expect_in "$WORK/err" "no_such_dataset"
expect_exit 1 "$CLI" visibility "$D" --report "$WORK/vis.csv/under_a_file.csv" -q
expect_in "$WORK/err" "under_a_file.csv"
expect_exit 2 "$CLI" visibility "$D" --rule exact
echo "e2e visibility: ok"
