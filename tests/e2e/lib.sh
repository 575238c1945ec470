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
expect_in() {  # expect_in FILE TEXT
  grep -qF -- "$2" "$1" || { cat "$1"; fail "'$2' not in $1"; }
}
