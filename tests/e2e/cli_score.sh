#!/usr/bin/env bash
# gtstudio-cli score: results made from the ground truth itself score perfectly under the
# original labels; under Vis the detections of fully occluded objects become false positives, and
# under Twenty the detections of objects below 20 % visible are ignored.
source "$(dirname "$0")/lib.sh"
D="$WORK/small"
expect_exit 0 "$CLI" synth --preset small --out "$D" --quiet
# Every annotation pose (model -> camera, metres) as a BOP result line (R row-major, t in mm).
R="$WORK/results.csv"
gt_as_results "$D" "$R"
[ "$(wc -l < "$R")" -gt 10 ] || fail "no results written"
expect_exit 0 "$CLI" score "$D" --results "$R"
cat "$WORK/out"
expect_row "$WORK/out" original '$3 == 0 && $4 == 0 && $8 == "1.0000"' \
  "original labels: ground truth as results must score F = 1"
expect_row "$WORK/out" vis '$3 != 0' \
  "vis: detections of fully occluded objects must be false positives"
expect_row "$WORK/out" twenty '$5 != 0 && $3 == 0' \
  "twenty: detections of objects below 20 % visible must be ignored, not false positives"
# The generator records its imposters; the ground truth stands on none of them.
grep -Eq '^imposters: 0 of [0-9]+ declared detections stand on one of the [1-9][0-9]* recorded imposters \(0\.00 %\)$' \
  "$WORK/out" || fail "score must count the detections on the generator's imposters"

grep -qE '^views evaluated: ([0-9]+) of \1 - the views the results cover' "$WORK/out" ||
  fail "results on every view: every view evaluated"

# Results of one view only score that view (they used to miss every object of all the others);
# a BOP targets file names the views to score, and a target view without results misses its
# objects.
key=$(sed -n 2p "$R" | cut -d, -f1,2)
{ head -1 "$R"; grep "^$key," "$R"; } > "$WORK/one_view.csv"
expect_exit 0 "$CLI" score "$D" --results "$WORK/one_view.csv" --quiet
expect_row "$WORK/out" original '$3 == 0 && $4 == 0 && $8 == "1.0000"' \
  "one view's results: the views without results must not be scored"
grep -qE '^views evaluated: 1 of [0-9]+ - the views the results cover' "$WORK/out" ||
  fail "one view evaluated"
other=$(sed -n '2,$p' "$R" | cut -d, -f1,2 | grep -v "^$key\$" | head -1)
target() { echo "{\"scene_id\": ${1%,*}, \"im_id\": ${1#*,}, \"obj_id\": 1, \"inst_count\": 1}"; }
echo "[$(target "$key"), $(target "$other")]" > "$WORK/targets.json"
expect_exit 0 "$CLI" score "$D" --results "$WORK/one_view.csv" --targets "$WORK/targets.json" --quiet
expect_row "$WORK/out" original '$3 == 0 && $4 > 0' \
  "targets: the target view without results must miss its objects"
expect_in "$WORK/out" "views evaluated: 2 of"
echo '[{"scene_id": 1, "im_id": "x", "obj_id": 1}]' > "$WORK/bad_targets.json"
expect_exit 1 "$CLI" score "$D" --results "$WORK/one_view.csv" --targets "$WORK/bad_targets.json"
expect_in "$WORK/err" "bad_targets.json"
expect_in "$WORK/err" "im_id"

# A project that removes one labelled instance the results detect: scored on the project, that
# detection is a false positive under the original labels; the dataset's own score is unchanged.
first=$(ls "$D"/annotations/T_*/cloud_*_object_*_*.txt | grep -v occlusion | sed -n 1p)
name=$(basename "$first" .txt)
scene=$(basename "$(dirname "$first")" | sed -E 's/^T_0*([0-9]+).*/\1/')
view=$(echo "$name" | sed -E 's/^cloud_0*([0-9]+)_object_.*/\1/')
obj=$(echo "$name" | sed -E 's/.*_object_0*([0-9]+)_[0-9]+$/\1/')
k=$(echo "$name" | sed -E 's/.*_([0-9]+)$/\1/')
P="$WORK/removed.gtsproj"
cat > "$P" <<JSON
{"format": "gtstudio-project", "version": 2, "dataset": "$D",
 "corrections": {"instances": [{"scene": $scene, "view": $view, "obj": $obj, "k": $k,
                                "removed": true}]}}
JSON
expect_exit 0 "$CLI" score "$P" --results "$R" --quiet
cat "$WORK/out"
expect_row "$WORK/out" original '$3 == 1 && $8 != "1.0000"' \
  "project: the detection of the removed instance must be the one false positive"
expect_in "$WORK/err" "corrected labels"

expect_exit 1 "$CLI" score "$D" --results "$WORK/missing.csv"
expect_in "$WORK/err" "missing.csv"
echo "e2e score: ok"
