#!/usr/bin/env bash
# train on a small synthetic dataset: a models folder with every object, refused when it exists
# (without --force) or lies inside the dataset; detect with it; sensor-stats on the real Kinect
# scene.
source "$(dirname "$0")/lib.sh"
D="$WORK/small"
M="$WORK/models"
expect_exit 0 "$CLI" synth --preset small --objects 3 --scenes 2 --views 1 --out "$D" --quiet
expect_exit 0 "$CLI" train "$D" --out "$M" --quiet
grep -qE '^trained 3 objects from [0-9]+ views in [0-9.]+ s \([0-9.]+ s per object\)$' \
  "$WORK/out" || fail "summary line"
tuw_features="$(grep '^features:' "$WORK/out")"
expect_in "$WORK/out" "features: sift "
[ -f "$M/models.json" ] || fail "no models.json"
for i in 1 2 3; do [ -s "$M/object_$i.bin" ] || fail "no object_$i.bin"; done
grep -q '"format": "gtstudio-models"' "$M/models.json" || fail "models.json format"
# Existing output without --force, and models inside the dataset, are refused.
expect_exit 1 "$CLI" train "$D" --out "$M" --quiet
expect_exit 0 "$CLI" train "$D" --out "$M" --force --quiet
expect_exit 1 "$CLI" train "$D" --out "$D/models_here" --quiet
expect_in "$WORK/err" "never written into a dataset"
[ ! -e "$D/models_here" ] || fail "models written into the dataset"

# detect with those models: BOP results and the JSON breakdown, which score reads; models of
# another dataset are refused; existing results need --force.
expect_exit 0 "$CLI" detect "$D" --models "$M" --out "$WORK/res.csv" --quiet
grep -qE '^detected [0-9]+ objects in 2 views' "$WORK/out" || fail "detect summary"
head -1 "$WORK/res.csv" | grep -q '^scene_id,im_id,obj_id,score,R,t,time$' || fail "CSV header"
grep -q '"clusters"' "$WORK/res.json" || fail "breakdown"
grep -q '"rule"' "$WORK/res.json" || fail "rule in breakdown"
expect_exit 0 "$CLI" score "$D" --results "$WORK/res.csv"
expect_in "$WORK/out" "views evaluated: 2 of 2 - the views the detection ran on"
# A run on one scene is scored on that scene's views alone (its breakdown lists them): it used
# to count every object of the other scene as missed, as --all-views still does.
# --shard K/N: every N-th scene; merge joins the shards into the whole run's results (the same
# rows and breakdown but for the measured times), and refuses a missing or repeated shard.
expect_exit 0 "$CLI" detect "$D" --models "$M" --out "$WORK/s1.csv" --shard 1/2 --quiet
expect_in "$WORK/out" "shard 1/2: 1 of 2 scenes"
expect_exit 0 "$CLI" detect "$D" --models "$M" --out "$WORK/s2.csv" --shard 2/2 --quiet
expect_exit 1 "$CLI" merge detect "$WORK/s1.csv" --out "$WORK/m.csv"
expect_in "$WORK/err" "shard 2/2 is missing"
expect_exit 1 "$CLI" merge detect "$WORK/s1.csv" "$WORK/s1.csv" --out "$WORK/m.csv"
expect_in "$WORK/err" "again"
[ ! -e "$WORK/m.csv" ] || fail "merge wrote output despite a refusal"
expect_exit 0 "$CLI" merge detect "$WORK/s2.csv" "$WORK/s1.csv" --out "$WORK/m.csv"
expect_in "$WORK/out" "merged 2 shards (2 views)"
untimed_csv() { cut -d, -f1-6 "$1"; }
untimed_json() { sed -E 's/"seconds":(\{[^}]*\}|[-0-9.e+]+)//g' "$1"; }
[ "$(untimed_csv "$WORK/m.csv")" = "$(untimed_csv "$WORK/res.csv")" ] || fail "merged CSV differs from the whole run's"
[ "$(untimed_json "$WORK/m.json")" = "$(untimed_json "$WORK/res.json")" ] || fail "merged breakdown differs from the whole run's"
# The same shards run by GNU parallel, two at once (the README's one-liner), merged the same.
command -v parallel >/dev/null || fail "GNU parallel is not installed (packaging/install-deps.sh)"
expect_exit 0 parallel --will-cite --halt now,fail=1 -j2 "$CLI" detect "$D" --models "$M" \
  --out "$WORK/par{}.csv" --shard {}/2 --quiet ::: 1 2
expect_exit 0 "$CLI" merge detect "$WORK"/par*.csv --out "$WORK/pm.csv"
[ "$(untimed_csv "$WORK/pm.csv")" = "$(untimed_csv "$WORK/res.csv")" ] || fail "parallel-merged CSV differs"
[ "$(untimed_json "$WORK/pm.json")" = "$(untimed_json "$WORK/res.json")" ] || fail "parallel-merged breakdown differs"
expect_exit 1 "$CLI" detect "$D" --models "$M" --out "$WORK/s3.csv" --shard 3/2 --quiet
expect_in "$WORK/err" "1 <= K <= N"
expect_exit 0 "$CLI" detect "$D" --models "$M" --out "$WORK/one.csv" --scenes 1 --quiet
grep -qE '^detected [0-9]+ objects in 1 view' "$WORK/out" || fail "detect --scenes summary"
expect_exit 0 "$CLI" score "$D" --results "$WORK/one.csv" --quiet
expect_in "$WORK/out" "views evaluated: 1 of 2 - the views the detection ran on"
fn_run=$(awk '$1 == "original" {print $4}' "$WORK/out")
expect_exit 0 "$CLI" score "$D" --results "$WORK/one.csv" --all-views --quiet
expect_in "$WORK/out" "views evaluated: 2 of 2 - every view"
fn_all=$(awk '$1 == "original" {print $4}' "$WORK/out")
[ -n "$fn_run" ] && [ "$fn_all" -gt "$fn_run" ] ||
  fail "--all-views must count the unrun scene's objects as missed ($fn_all vs $fn_run)"
expect_exit 1 "$CLI" detect "$D" --models "$M" --out "$WORK/res.csv" --quiet
expect_in "$WORK/err" "pass --force"
expect_exit 0 "$CLI" synth --preset small --objects 3 --scenes 1 --views 1 --seed 7 --out "$WORK/other" --quiet
expect_exit 1 "$CLI" detect "$WORK/other" --models "$M" --out "$WORK/o.csv" --quiet
expect_in "$WORK/err" "was trained from"
# --params: an override is used (the breakdown lists it), a misspelt key is refused by name.
printf '{"rules": {"r_nn": 2.5}, "pose": {"iterations": 400}}\n' > "$WORK/params.json"
expect_exit 0 "$CLI" detect "$D" --models "$M" --out "$WORK/p.csv" --params "$WORK/params.json" --quiet
grep -Eq '"r_nn": ?2\.5' "$WORK/p.json" || fail "r_nn override not in the breakdown"
grep -Eq '"iterations": ?400' "$WORK/p.json" || fail "iterations override not in the breakdown"
grep -Eq '"r_color": ?0\.[0-9]+' "$WORK/p.json" || fail "learnt r_color not in the breakdown"
printf '{"rules": {"rnn": 2.5}}\n' > "$WORK/params.json"
expect_exit 1 "$CLI" detect "$D" --models "$M" --out "$WORK/q.csv" --params "$WORK/params.json" --quiet
expect_in "$WORK/err" 'unknown parameter "rules.rnn"'
[ ! -e "$WORK/q.csv" ] || fail "results written despite a bad parameters file"
# --verify mcts: every view's hypotheses verified together; the breakdown records the solution.
expect_exit 0 "$CLI" detect "$D" --models "$M" --out "$WORK/v.csv" --verify mcts --quiet
grep -Eq '"reward": ?-?[0-9]' "$WORK/v.json" || fail "no verification reward in the breakdown"
grep -Eq '"method": ?"mcts"' "$WORK/v.json" || fail "verification method not in the breakdown"
expect_exit 0 "$CLI" score "$D" --results "$WORK/v.csv" --quiet
expect_exit 1 "$CLI" detect "$D" --models "$M" --out "$WORK/w.csv" --verify exhaustive --quiet
expect_in "$WORK/err" "known: none, mcts"
# --physics: the solutions settled on the table; refused without the verification.
expect_exit 0 "$CLI" detect "$D" --models "$M" --out "$WORK/vp.csv" --verify mcts --physics --quiet
grep -Eq '"physics": ?true' "$WORK/vp.json" || fail "physics not recorded in the breakdown"
grep -Eq '"simulations": ?[1-9]' "$WORK/vp.json" || fail "no simulations recorded"
expect_exit 1 "$CLI" detect "$D" --models "$M" --out "$WORK/w.csv" --physics --quiet
expect_in "$WORK/err" "--verify mcts"
# eval --with: the verified runs as rows beside the methods, with their pose accuracy.
expect_exit 0 "$CLI" eval "$D" --results "$WORK/p.csv" --with "$WORK/v.csv" --with "$WORK/vp.csv" --report "$WORK/vreport" --quiet
expect_in "$WORK/out" "Willow-Vis [no blending + MCTS]"
expect_in "$WORK/out" "Willow-Vis [no blending + MCTS + physics]"
expect_in "$WORK/out" "no blending + MCTS + physics"
grep -q "Willow-Vis,none,mcts+physics,as-detected," "$WORK/vreport/methods.csv" || fail "verified rows not in methods.csv"
expect_exit 1 "$CLI" eval "$D" --results "$WORK/p.csv" --with "$WORK/missing.csv" --quiet
expect_in "$WORK/err" "missing.json"

# A BOP dataset trains from its train/ split: the same training views as the TUW copy of the
# same dataset, so the same feature counts.
expect_exit 0 "$CLI" convert "$D" --to bop --out "$WORK/bop" --quiet
# (Paths relative to the working folder, as a user types them.)
(cd "$WORK" && expect_exit 0 "$CLI" train bop --out bop_models --quiet)
grep -qE '^trained 3 objects from [0-9]+ views' "$WORK/out" || fail "BOP training views not read"
[ -n "$tuw_features" ] && [ "$(grep '^features:' "$WORK/out")" = "$tuw_features" ] ||
  fail "BOP and TUW training views give different features"
expect_exit 0 "$CLI" detect "$WORK/bop" --models "$WORK/bop_models" --out "$WORK/bop.csv" --quiet
# Without train/, every object (textured meshes) trains on 40 views rendered from its mesh.
rm -rf "$WORK/bop/train"
expect_exit 0 "$CLI" train "$WORK/bop" --out "$WORK/rendered_models" --quiet
[ "$(grep -c 'trained on 40 views rendered from its mesh' "$WORK/out")" = 3 ] ||
  fail "objects without training views must train on rendered views"
expect_exit 0 "$CLI" detect "$WORK/bop" --models "$WORK/rendered_models" --out "$WORK/r.csv" --quiet
grep -qE '^detected [1-9][0-9]* objects' "$WORK/out" || fail "nothing detected with rendered models"

# sensor-stats on the real Kinect scene: the floor's bins and the depth step near 1 m.
expect_exit 0 "$CLI" sensor-stats "$SHARED/data/pcl/milk_cartoon_all_small_clorox.pcd"
grep -qE '^  1\.0-1\.1 m +[0-9]+ +[0-9.]+ mm +[0-9.]+ mm$' "$WORK/out" || fail "1.0 m bin"
grep -qE '^  depth step near 1 m: 2\.[89][0-9] mm' "$WORK/out" || fail "depth step"
expect_exit 1 "$CLI" sensor-stats "$SHARED/data/pcl/milk_color.pcd"
expect_in "$WORK/err" "milk_color.pcd"
echo "ok"
