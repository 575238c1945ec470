#!/usr/bin/env bash
# run_fuzzer.sh HARNESS SEEDS WORK SECONDS: runs one libFuzzer harness for SECONDS on a fresh
# working corpus (new inputs go to WORK/corpus; the committed SEEDS are only read), with the
# limits CI can afford, and prints libFuzzer's final statistics. Exits non-zero on a finding.
set -euo pipefail
harness="$1" seeds="$2" work="$3" seconds="$4"
rm -rf "$work"
mkdir -p "$work/corpus" "$work/artifacts" "$work/tmp"
export TMPDIR="$work/tmp"
# Leaks are findings too; UBSan stops at the first report.
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:symbolize=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-halt_on_error=1:print_stacktrace=1}"
set +e
"$harness" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2560 -max_len=65536 \
  -print_final_stats=1 -artifact_prefix="$work/artifacts/" "$work/corpus" "$seeds" \
  > "$work/log" 2>&1
rc=$?
set -e
grep -E "^stat::number_of_executed_units|^stat::peak_rss_mb|^#[0-9]+.*DONE" "$work/log" || true
if [ "$rc" -ne 0 ]; then
  tail -60 "$work/log"
  echo "FINDING: $(ls "$work/artifacts")" >&2
fi
exit "$rc"
