#!/bin/bash
# Prints how long skinrender takes to refuse each hostile file of tests/test_hostile_inputs.cpp
# (issue 15: goal under 2 s each on the 2-core CI machine): the median of 3 runs, and the
# largest peak RSS of the 3. The test binary writes the files and records each case's
# arguments (SKIN_HOSTILE_CASES); this script replays exactly those. Time is a benchmark
# figure, not a test assertion.
#
#   scripts/hostile_refusal_times.sh [BUILD_DIR]      (default: build)
set -euo pipefail

BUILD=${1:-build}
TEST_BIN="$BUILD/tests/test_hostile_inputs"
[ -x "$TEST_BIN" ] || TEST_BIN="$BUILD/test_hostile_inputs"
[ -x "$TEST_BIN" ] || { echo "hostile_refusal_times: no test_hostile_inputs in $BUILD" >&2; exit 1; }
SKINRENDER="$BUILD/skinrender"
CASES=$(mktemp)
TIMES=$(mktemp)
trap 'rm -f "$CASES" "$TIMES"' EXIT
SKIN_HOSTILE_CASES="$CASES" "$TEST_BIN" >/dev/null || {
  echo "hostile_refusal_times: test_hostile_inputs failed; the times below are of refusals it did not accept" >&2
}

printf '%-34s %5s %10s %12s\n' "case" "exit" "median_s" "peak_rss_MB"
while IFS=$'\t' read -r -a fields; do
  name=${fields[0]}
  args=("${fields[@]:1}")

  times=()
  rss=0
  code=0
  for _ in 1 2 3; do
    /usr/bin/time -o "$TIMES" -f '%e %M' "$SKINRENDER" "${args[@]}" >/dev/null 2>&1 && code=0 || code=$?
    # time writes "Command exited with non-zero status N" before its own line
    line=$(tail -1 "$TIMES")
    times+=("${line% *}")
    kib=${line#* }
    [ "$kib" -gt "$rss" ] && rss=$kib
  done
  median=$(printf '%s\n' "${times[@]}" | sort -g | sed -n 2p)
  printf '%-34s %5s %10s %12s\n' "$name" "$code" "$median" "$((rss / 1024))"
done <"$CASES"
