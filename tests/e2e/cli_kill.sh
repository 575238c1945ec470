#!/usr/bin/env bash
# Kill trials: synth, convert and export killed (SIGKILL) at random moments, many times. Every
# trial must end with the output absent, or complete and equal to an uninterrupted run; with
# --force onto an existing output, that output must survive the kill intact (or be the complete
# new one). The next run cleans up what the killed one left beside OUT, and says so.
source "$(dirname "$0")/lib.sh"
TRIALS="${GTS_KILL_TRIALS:-12}"
FORCED="${GTS_KILL_FORCED_TRIALS:-8}"
RANDOM=8  # the same moments on every run of the test

S="$WORK/source"
expect_exit 0 "$CLI" synth --preset small --out "$S" --quiet
# The uninterrupted outputs, and how long each command takes (ms).
declare -A REF DURATION
run_cmd() {  # run_cmd NAME OUT [extra args]: the command line of NAME writing to OUT
  local name="$1" out="$2"; shift 2
  case "$name" in
    synth) echo "$CLI synth --preset small --out $out --quiet $*" ;;
    convert) echo "$CLI convert $S --to bop --out $out --quiet $*" ;;
    export) echo "$CLI export $S --out $out --quiet $*" ;;
  esac
}
for name in synth convert export; do
  REF[$name]="$WORK/ref_$name"
  start=$(date +%s%N)
  $(run_cmd "$name" "${REF[$name]}") > /dev/null || fail "$name: the uninterrupted run failed"
  DURATION[$name]=$(( ($(date +%s%N) - start) / 1000000 ))
done

# kill_at NAME OUT MS [extra args]: starts the command, SIGKILLs it after MS ms (if still
# running), and waits for it.
kill_at() {
  local name="$1" out="$2" ms="$3"; shift 3
  $(run_cmd "$name" "$out" "$@") > /dev/null 2>&1 &
  local pid=$!
  sleep "$(printf '%d.%03d' $((ms / 1000)) $((ms % 1000)))"
  kill -9 "$pid" 2>/dev/null || true
  wait "$pid" 2>/dev/null || true
}
# leftovers OUT: what runs left beside OUT (hidden working folders)
leftovers() { find "$(dirname "$1")" -maxdepth 1 -name ".$(basename "$1").*" | wc -l; }

for name in synth convert export; do
  absent=0 complete=0
  for trial in $(seq "$TRIALS"); do
    out="$WORK/kill_${name}"
    rm -rf "$out"
    kill_at "$name" "$out" $(( RANDOM % (DURATION[$name] + 200) ))
    if [ ! -e "$out" ]; then
      absent=$((absent + 1))
    else
      diff -r "$out" "${REF[$name]}" > "$WORK/diff" 2>&1 ||
        { head -20 "$WORK/diff"; fail "$name trial $trial: a partial output under the final name"; }
      complete=$((complete + 1))
    fi
  done
  # The next run finishes, cleans up after the killed ones, and equals the reference.
  rm -rf "$out"
  expect_exit 0 $(run_cmd "$name" "$out")
  diff -r "$out" "${REF[$name]}" > /dev/null || fail "$name: the run after the kills differs"
  [ "$(leftovers "$out")" -eq 0 ] || fail "$name: working folders of killed runs remain"
  echo "kill trials, $name: $TRIALS killed, $absent left no output, $complete a complete one"

  # --force onto an existing output: the old one stays until the new one is complete.
  kept=0 replaced=0
  for trial in $(seq "$FORCED"); do
    out="$WORK/forced_${name}"
    rm -rf "$out"
    mkdir -p "$out" && echo "the user's old data" > "$out/old.txt"
    kill_at "$name" "$out" $(( RANDOM % (DURATION[$name] + 200) )) --force
    if [ -e "$out/old.txt" ]; then
      [ "$(cat "$out/old.txt")" = "the user's old data" ] || fail "$name: old data changed"
      [ "$(ls -A "$out" | wc -l)" -eq 1 ] || fail "$name forced trial $trial: old output mixed"
      kept=$((kept + 1))
    elif [ -e "$out" ]; then
      diff -r "$out" "${REF[$name]}" > /dev/null ||
        fail "$name forced trial $trial: neither the old nor the complete new output"
      replaced=$((replaced + 1))
    else
      # Killed between the two renames: the old output is beside OUT, and the next run puts it
      # back before anything else.
      expect_exit 0 $(run_cmd "$name" "$WORK/unused_$name")
      [ -e "$out/old.txt" ] && continue
      fail "$name forced trial $trial: the old output is gone"
    fi
  done
  echo "kill trials, $name --force: $FORCED killed, old output intact $kept, new complete $replaced"
done

# What a killed run leaves is cleaned up by the next one, with a note.
out="$WORK/noted"
rm -rf "$out"
kill_at synth "$out" $(( DURATION[synth] / 2 ))
[ "$(leftovers "$out")" -ge 1 ] || fail "the killed synth left no working folder to clean up"
"$CLI" synth --preset small --out "$out" > "$WORK/out" 2>&1 || fail "synth after a kill failed"
expect_in "$WORK/out" "left incomplete by a run that was killed"
echo "e2e kill: ok"
