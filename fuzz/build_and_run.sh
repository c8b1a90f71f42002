#!/bin/bash
# Builds the glTF loader fuzz target with clang (libFuzzer + ASan + UBSan), generates the
# seed corpus (files this project writes itself, see make_seed_corpus.cpp) and fuzzes until
# RUNS executions or SECONDS, whichever comes first, then prints the executions count.
# Exit status: 0 clean, non-zero when the fuzzer found a crash (the input is left in
# $WORK/artifacts/) or the build failed.
#
#   fuzz/build_and_run.sh [SECONDS [RUNS]]   (default 300 and 1000000; env: FUZZ_WORK=dir,
#                                             CXX=clang++, FUZZ_BUDGET_MB=2048)
#
# Memory: the loader runs with its real limits and a budget of FUZZ_BUDGET_MB, and libFuzzer's
# -rss_limit_mb and -malloc_limit_mb are that same number, so an input the budget admits but
# that costs more than the budget says fails the run. ASan's quarantine is kept small so the
# RSS measured is the loader's.
#
# tinygltf is Debian's shared library, so it is not instrumented for coverage: the fuzzer
# steers by our code (pre-scan, accessors, conversion) and ASan still checks every access
# our code makes into what tinygltf returns.
set -eu

SECONDS_TO_RUN=${1:-300}
RUNS=${2:-1000000}
BUDGET_MB=${FUZZ_BUDGET_MB:-2048}
ROOT=$(cd "$(dirname "$0")/.." && pwd)
WORK=${FUZZ_WORK:-$ROOT/build-fuzz}
CXX=${CXX:-clang++}
mkdir -p "$WORK/obj" "$WORK/corpus" "$WORK/seeds" "$WORK/artifacts"

FLAGS="-std=c++17 -g -O1 -fno-omit-frame-pointer -fsanitize=address,undefined -fno-sanitize-recover=undefined -I$ROOT/src $(pkg-config --cflags stb)"
# Every source of the scene library, as CMake's GLOB_RECURSE collects them (the loader is split
# over src/scene/gltf/), and of the base library below it (image decoding, PNG encoding).
SRCS=$(cd "$ROOT/src" && find base scene -name '*.cpp' | sort)

OBJS=""
for s in $SRCS; do
  obj="$WORK/obj/$(echo "$s" | tr / _ | sed 's/\.cpp$/.o/')"
  $CXX $FLAGS -fsanitize=fuzzer-no-link -c "$ROOT/src/$s" -o "$obj"
  OBJS="$OBJS $obj"
done

$CXX $FLAGS -fsanitize=fuzzer "$ROOT/fuzz/fuzz_gltf_loader.cpp" $OBJS -ltinygltf \
  -o "$WORK/fuzz_gltf_loader"
$CXX $FLAGS "$ROOT/fuzz/make_seed_corpus.cpp" $OBJS -ltinygltf -o "$WORK/make_seed_corpus"

rm -f "$WORK/seeds/"*
"$WORK/make_seed_corpus" "$WORK/seeds"
echo "fuzz: $(ls "$WORK/seeds" | wc -l) seed files, fuzzing for ${SECONDS_TO_RUN}s"

# New inputs go to corpus/ (kept between runs); seeds/ is regenerated each time.
set +e
SKIN_FUZZ_BUDGET_MB="$BUDGET_MB" ASAN_OPTIONS="quarantine_size_mb=16:${ASAN_OPTIONS:-}" \
  "$WORK/fuzz_gltf_loader" "$WORK/corpus" "$WORK/seeds" \
  -dict="$ROOT/fuzz/gltf.dict" \
  -max_total_time="$SECONDS_TO_RUN" -runs="$RUNS" \
  -timeout=10 -rss_limit_mb="$BUDGET_MB" -malloc_limit_mb="$BUDGET_MB" -max_len=65536 \
  -artifact_prefix="$WORK/artifacts/" -print_final_stats=1 2>&1 | tee "$WORK/last_run.log"
status=${PIPESTATUS[0]}
set -e
executions=$(sed -n 's/^stat::number_of_executed_units: *//p' "$WORK/last_run.log" | tail -1)
echo "fuzz: ${executions:-unknown} executions in at most ${SECONDS_TO_RUN}s (limit $RUNS), memory budget, -rss_limit_mb and -malloc_limit_mb ${BUDGET_MB} MB, exit status $status"
exit "$status"
