#!/usr/bin/env bash
# synth --preset small, info, convert to BOP and back: poses (1e-6) and labels survive.
source "$(dirname "$0")/lib.sh"
D="$WORK/small"
expect_exit 0 "$CLI" synth --preset small --out "$D"
expect_in "$WORK/out" "wrote"
expect_exit 0 "$CLI" info "$D"
expect_in "$WORK/out" "format:    willow"
expect_in "$WORK/out" "models:    6"
expect_in "$WORK/out" "scenes:    3"
expect_exit 0 "$CLI" info "$D" --json
expect_in "$WORK/out" '"views": 12'

expect_exit 0 "$CLI" convert "$D" --to bop --out "$WORK/bop"
expect_exit 0 "$CLI" info "$WORK/bop"
expect_in "$WORK/out" "format:    bop"
expect_exit 0 "$CLI" convert "$WORK/bop" --to willow --out "$WORK/back"
expect_exit 0 "$CLI" diff "$D" "$WORK/bop"
expect_in "$WORK/out" "equal"
expect_exit 0 "$CLI" diff "$D" "$WORK/back"
expect_in "$WORK/out" "equal"

# The same seed gives the same dataset; a converted copy compares equal to a fresh BOP synth.
expect_exit 0 "$CLI" synth --preset small --format bop --out "$WORK/small_bop"
expect_exit 0 "$CLI" diff "$D" "$WORK/small_bop"
expect_in "$WORK/out" "equal"
echo "e2e roundtrip: ok"
