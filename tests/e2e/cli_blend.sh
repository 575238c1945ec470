#!/usr/bin/env bash
# Blending end to end on a small synthetic dataset: train --blender writes blender.json beside
# the models (refused without --force once there), detect --blending uses it, and eval reports
# the three methods on the three label sets with leave-one-out thresholds, as a table, a report
# folder and JSON.
source "$(dirname "$0")/lib.sh"
D="$WORK/small"
M="$WORK/models"
expect_exit 0 "$CLI" synth --preset small --objects 3 --scenes 2 --views 2 --out "$D" --quiet
expect_exit 0 "$CLI" train "$D" --out "$M" --blender --views-per-object 2 --occlusions-per-view 2 --quiet
grep -qE '^simulated [0-9]+ occlusions in [0-9.]+ s; the true object is a candidate in [0-9]+$' \
  "$WORK/out" || { cat "$WORK/out"; fail "simulation summary"; }
grep -qE '^blender blending\+mf: [1-9][0-9]* examples' "$WORK/out" || fail "blender summary"
[ -f "$M/models.json" ] && [ -f "$M/blender.json" ] || fail "models.json and blender.json"
grep -q '"format": "gtstudio-blender"' "$M/blender.json" || fail "blender.json format"
# The blender alone for existing models: refused over an existing blender.json without --force.
expect_exit 1 "$CLI" train "$D" --models "$M" --blender --quiet
expect_in "$WORK/err" "pass --force"
expect_exit 0 "$CLI" train "$D" --models "$M" --blender --views-per-object 1 --occlusions-per-view 2 --force --quiet
expect_exit 1 "$CLI" train "$D" --models "$M" --quiet
expect_in "$WORK/err" "--models trains only the blender"

# detect with blending: the breakdown says which method and every candidate's blended score.
expect_exit 0 "$CLI" detect "$D" --models "$M" --out "$WORK/b.csv" --blending blending+mf --blend-threshold -100 --quiet
grep -Eq '"blending": ?"blending\+mf"' "$WORK/b.json" || fail "method not in the breakdown"
grep -Eq '"blended": ?-?[0-9]' "$WORK/b.json" || fail "no blended score in the breakdown"
expect_exit 1 "$CLI" detect "$D" --models "$M" --out "$WORK/x.csv" --blending blend --quiet
expect_in "$WORK/err" "unknown blending method 'blend'"
# Without a blender, blending is refused by name.
rm "$M/blender.json"
expect_exit 1 "$CLI" detect "$D" --models "$M" --out "$WORK/y.csv" --blending blending --quiet
expect_in "$WORK/err" "train --blender"
expect_exit 0 "$CLI" train "$D" --models "$M" --blender --views-per-object 2 --occlusions-per-view 2 --quiet

# eval: nine rows, the report folder, JSON; imported results without a breakdown are refused.
expect_exit 0 "$CLI" detect "$D" --models "$M" --out "$WORK/r.csv" --quiet
expect_exit 0 "$CLI" eval "$D" --results "$WORK/r.csv" --report "$WORK/report" --quiet
for row in "Willow [no blending]" "Willow-Vis [blending]" "Willow-20 [blending+mf]"; do
  expect_in "$WORK/out" "$row"
done
[ "$(grep -cE '^Willow(-Vis|-20)? \[' "$WORK/out")" -eq 9 ] || fail "nine method rows"
grep -qE '^blending\+mf +[0-9]+ ' "$WORK/out" || fail "no pose errors row"
expect_in "$WORK/out" "views evaluated: 4 of 4"
for f in report.md methods.csv scenes.csv poses.csv report.json per_scene_f_vis.png precision_recall_vis.png pose_errors.png visibility.png; do
  [ -s "$WORK/report/$f" ] || fail "report/$f"
done
[ "$(wc -l < "$WORK/report/methods.csv")" -eq 10 ] || fail "methods.csv rows"
# Two scenes, three methods, three label sets: one chosen setting per scene and row.
[ "$(wc -l < "$WORK/report/scenes.csv")" -eq 19 ] || fail "scenes.csv rows"
expect_exit 1 "$CLI" eval "$D" --results "$WORK/r.csv" --report "$WORK/report" --quiet
expect_in "$WORK/err" "--force"
expect_exit 0 "$CLI" eval "$D" --results "$WORK/r.csv" --json --quiet
grep -q '"format": "gtstudio-evaluation"' "$WORK/out" || fail "JSON report format"
[ "$(grep -cE '"label_set": "Willow(-Vis|-20)?"' "$WORK/out")" -eq 9 ] || fail "JSON rows"
grep -qE '"ar_mssd": ' "$WORK/out" || fail "no pose accuracy in the JSON"
cp "$WORK/r.csv" "$WORK/imported.csv"
expect_exit 1 "$CLI" eval "$D" --results "$WORK/imported.csv" --quiet
expect_in "$WORK/err" "imported.json"
echo "ok"
