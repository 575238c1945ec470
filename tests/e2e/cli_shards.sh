#!/usr/bin/env bash
# --shard K/N for synth, export and visibility: the shards, run two at once by GNU parallel (the
# README's one-liners), merge into exactly what one run writes - every file of a dataset or an
# export the same bytes (diff -r), a visibility report the same but for its wall time - and merge
# refuses a missing, repeated or foreign shard by name.
source "$(dirname "$0")/lib.sh"
command -v parallel >/dev/null || fail "GNU parallel is not installed (packaging/install-deps.sh)"
run_shards() {  # run_shards N CMD... ({} is the shard's index)
  local n="$1"; shift
  expect_exit 0 parallel --will-cite --halt now,fail=1 -j2 "$@" ::: $(seq 1 "$n")
}
# Without the manifest, which only shards have, the merged tree is the whole run's.
same_tree() {  # same_tree WHOLE MERGED
  diff -r "$1" "$2" > "$WORK/diff" || { head -40 "$WORK/diff"; fail "$2 differs from $1"; }
}

# synth: 3 shards of a small dataset (4 scenes, 5 objects: shards of 2, 1 and 1 scenes), in the
# TUW and the BOP layout.
for format in willow bop; do
  W="$WORK/synth_$format"
  expect_exit 0 "$CLI" synth --preset small --objects 5 --scenes 4 --views 2 --format "$format" \
    --out "$W" --quiet
  run_shards 3 "$CLI" synth --preset small --objects 5 --scenes 4 --views 2 --format "$format" \
    --out "$W.part{}" --shard {}/3 --quiet
  [ -f "$W.part1/gtstudio-shard.json" ] || fail "a synth shard has no manifest"
  expect_exit 0 "$CLI" merge synth "$W".part{1,2,3} --out "$W.merged"
  expect_in "$WORK/out" "merged 3 shards: 5 objects, 4 scenes, 8 views"
  same_tree "$W" "$W.merged"
done
W="$WORK/synth_willow"
# A missing shard, a shard given twice and a shard of another dataset are refused; nothing is
# written then.
expect_exit 1 "$CLI" merge synth "$W".part{1,2} --out "$WORK/bad"
expect_in "$WORK/err" "shard 3/3 is missing"
expect_exit 1 "$CLI" merge synth "$W".part{1,2,2,3} --out "$WORK/bad"
expect_in "$WORK/err" "again"
expect_exit 0 "$CLI" synth --preset small --objects 5 --scenes 4 --views 2 --seed 7 \
  --out "$WORK/other2" --shard 2/3 --quiet
expect_exit 1 "$CLI" merge synth "$W.part1" "$WORK/other2" "$W.part3" --out "$WORK/bad"
expect_in "$WORK/err" "not a shard of the same run"
expect_exit 1 "$CLI" merge synth "$W" "$W.part2" "$W.part3" --out "$WORK/bad"
expect_in "$WORK/err" "is not a shard's output"
[ ! -e "$WORK/bad" ] || fail "a refused merge wrote its output"
expect_exit 1 "$CLI" merge synth "$W".part{1,2,3} --out "$W.part1/merged"
expect_in "$WORK/err" "inside it"
# An existing output needs --force, and is replaced only by a complete merge.
expect_exit 1 "$CLI" merge synth "$W".part{1,2,3} --out "$W.merged"
expect_exit 0 "$CLI" merge synth "$W".part{1,2,3} --out "$W.merged" --force
same_tree "$W" "$W.merged"

# export: the TUW dataset's corrected ground truth, whole and in 3 shards.
expect_exit 0 "$CLI" export "$W" --out "$WORK/exp" --quiet
run_shards 3 "$CLI" export "$W" --out "$WORK/exp.part{}" --shard {}/3 --quiet
expect_exit 0 "$CLI" merge export "$WORK"/exp.part{3,1,2} --out "$WORK/exp.merged"
expect_in "$WORK/out" "merged 3 shards (8 views"
same_tree "$WORK/exp" "$WORK/exp.merged"
# With a project's corrections in scenes of two shards, the change summary joins as well.
read -r o1 k1 <<< "$(pick_instance "$W" 1 0)"
read -r o2 k2 <<< "$(pick_instance "$W" 2 1)"
[ -n "$k1" ] && [ -n "$k2" ] || fail "no instance to correct"
P="$WORK/corrected.gtsproj"
correction_project "$P" "$W" "1 0 $o1 $k1" "2 1 $o2 $k2"
expect_exit 0 "$CLI" export "$W" --project "$P" --out "$WORK/cexp" --quiet
run_shards 2 "$CLI" export "$W" --project "$P" --out "$WORK/cexp.part{}" --shard {}/2 --quiet
expect_exit 0 "$CLI" merge export "$WORK"/cexp.part{1,2} --out "$WORK/cexp.merged"
same_tree "$WORK/cexp" "$WORK/cexp.merged"
expect_in "$WORK/cexp.merged/changes.csv" "behind the box"
expect_in "$WORK/cexp.merged/changes.csv" "2,1,$o2,$k2,removed,"
# Shards of exports with other corrections are not one run.
expect_exit 0 "$CLI" export "$W" --out "$WORK/plain.part2" --shard 2/2 --quiet
expect_exit 1 "$CLI" merge export "$WORK/cexp.part1" "$WORK/plain.part2" --out "$WORK/bad"
expect_in "$WORK/err" "not a shard of the same run as $WORK/cexp.part1 (corrections differ)"
expect_exit 1 "$CLI" merge export "$W".part{1,2,3} --out "$WORK/bad"
expect_in "$WORK/err" "is a shard of synth, not of export"

# visibility: shards write JSON reports; merged to the CSV and the JSON one run writes.
expect_exit 0 "$CLI" visibility "$W" --report "$WORK/vis.csv" --quiet
expect_exit 0 "$CLI" visibility "$W" --report "$WORK/vis.json" --quiet
expect_exit 1 "$CLI" visibility "$W" --report "$WORK/part.csv" --shard 1/3 --quiet
expect_in "$WORK/err" "a shard needs --report FILE.json"
run_shards 3 "$CLI" visibility "$W" --report "$WORK/vis.part{}.json" --shard {}/3 --quiet
expect_exit 0 "$CLI" merge visibility "$WORK"/vis.part{1,2,3}.json --out "$WORK/vis.merged.csv"
expect_in "$WORK/out" "merged 3 shards (8 views)"
cmp "$WORK/vis.csv" "$WORK/vis.merged.csv" || fail "merged visibility CSV differs"
expect_exit 0 "$CLI" merge visibility "$WORK"/vis.part{2,3,1}.json --out "$WORK/vis.merged.json"
untimed() { grep -v '^  "seconds": ' "$1"; }
[ "$(untimed "$WORK/vis.json")" = "$(untimed "$WORK/vis.merged.json")" ] ||
  fail "merged visibility JSON differs from the whole run's"
# More shards than scenes: the empty ones compute nothing, and merge all the same.
run_shards 6 "$CLI" visibility "$W" --report "$WORK/vis6.part{}.json" --shard {}/6 --quiet
grep -q '"instances": \[\]' "$WORK/vis6.part6.json" || fail "an empty shard computed views"
expect_exit 0 "$CLI" merge visibility "$WORK"/vis6.part{1,2,3,4,5,6}.json --out "$WORK/vis6.csv"
cmp "$WORK/vis.csv" "$WORK/vis6.csv" || fail "the merge of 6 shards differs"
expect_exit 1 "$CLI" merge visibility "$WORK"/vis.part{1,3}.json --out "$WORK/bad.csv"
expect_in "$WORK/err" "shard 2/3 is missing"
expect_exit 1 "$CLI" merge visibility "$WORK/vis.json" --out "$WORK/bad.csv"
expect_in "$WORK/err" "is not a shard's report"
echo "shards e2e: ok"
