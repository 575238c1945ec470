# Shared helpers of the e2e scripts: CLI path, a fresh work folder, assertions.
set -euo pipefail
CLI="$1"
WORK="$2"
SHARED="$3"
rm -rf "$WORK"
mkdir -p "$WORK"
fail() { echo "FAIL: $*" >&2; exit 1; }
# expect_exit CODE CMD...: runs CMD, fails unless it exits with CODE; output in $WORK/out, err.
expect_exit() {
  local want="$1"; shift
  set +e
  "$@" >"$WORK/out" 2>"$WORK/err"
  local got=$?
  set -e
  if [ "$got" -ne "$want" ]; then
    echo "--- stdout"; cat "$WORK/out"; echo "--- stderr"; cat "$WORK/err"
    fail "'$*' exited $got, expected $want"
  fi
}
# expect_row FILE KEY CONDITION MESSAGE: FILE has exactly one line whose first field is KEY, and
# the awk CONDITION (on $2, $3, ...) holds for it; a missing row fails as a wrong one does.
expect_row() {
  local file="$1" key="$2" cond="$3" msg="$4"
  awk -v k="$key" '$1 == k { n++; if (!('"$cond"')) bad = 1 } END { exit !(n == 1 && !bad) }' \
    "$file" || { cat "$file"; fail "$msg (row '$key' missing or wrong)"; }
}
expect_in() {  # expect_in FILE TEXT
  grep -qF -- "$2" "$1" || { cat "$1"; fail "'$2' not in $1"; }
}
# gt_as_results DATASET FILE: writes every ground-truth pose of a TUW dataset (model -> camera,
# metres) as a BOP results file (R row-major, t in mm, score 1) - a perfect detector.
gt_as_results() {
  local dataset="$1" out="$2" f name scene view obj
  echo "scene_id,im_id,obj_id,score,R,t,time" > "$out"
  for f in "$dataset"/annotations/T_*/cloud_*_object_*_*.txt; do
    name=$(basename "$f" .txt)
    case "$name" in *occlusion*) continue ;; esac
    scene=$(basename "$(dirname "$f")" | sed -E 's/^T_0*([0-9]+).*/\1/')
    view=$(echo "$name" | sed -E 's/^cloud_0*([0-9]+)_object_.*/\1/')
    [ -n "$view" ] || view=0
    obj=$(echo "$name" | sed -E 's/.*_object_0*([0-9]+)_[0-9]+$/\1/')
    tr -s ' \t\n' ' ' < "$f" | awk -v s="$scene" -v v="$view" -v o="$obj" '{
      printf "%d,%d,%d,1.0,%s %s %s %s %s %s %s %s %s,%.6f %.6f %.6f,-1\n", s, v, o,
        $1, $2, $3, $5, $6, $7, $9, $10, $11, $4 * 1000, $8 * 1000, $12 * 1000 }' >> "$out"
  done
}
# pick_instance DATASET SCENE VIEW: "obj k" of an annotation of scene SCENE (1-9), view VIEW
# (0-9) of a TUW dataset, with less than half of it occluded.
pick_instance() {
  local f
  for f in "$1"/annotations/T_0"$2"_*/cloud_000000000"$3"_occlusion_object_*_*.txt; do
    if awk '{ exit !($1 < 0.5) }' "$f"; then
      basename "$f" .txt | sed -E 's/.*_object_0*([0-9]+)_([0-9]+)$/\1 \2/'
      return
    fi
  done
}
# correction_project FILE DATASET "SCENE VIEW OBJ K" "SCENE VIEW OBJ K": a project that labels
# the first instance fully occluded by hand (logged with the reason "behind the box") and removes
# the second.
correction_project() {
  local s1 v1 o1 k1 s2 v2 o2 k2
  read -r s1 v1 o1 k1 <<< "$3"
  read -r s2 v2 o2 k2 <<< "$4"
  cat > "$1" <<JSON
{"format": "gtstudio-project", "version": 2, "dataset": "$2",
 "corrections": {
  "instances": [
   {"scene": $s1, "view": $v1, "obj": $o1, "k": $k1, "label": "fully_occluded", "provenance": "manual"},
   {"scene": $s2, "view": $v2, "obj": $o2, "k": $k2, "removed": true}],
  "change_log": [
   {"time": "2024-05-01T12:00:00Z", "action": "do", "scene": $s1, "view": $v1, "obj": $o1,
    "index": $k1, "field": "label", "old": "partial", "new": "fully_occluded",
    "reason": "behind the box", "command": "Set label"}]}}
JSON
}
