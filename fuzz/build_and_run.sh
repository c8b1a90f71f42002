#!/bin/sh
# Builds the glTF loader fuzz target with clang (libFuzzer + ASan + UBSan), generates the
# seed corpus (files this project writes itself, see make_seed_corpus.cpp) and fuzzes for a
# bounded time. Exit status: 0 clean, non-zero when the fuzzer found a crash (the input is
# left in $WORK/artifacts/) or the build failed.
#
#   fuzz/build_and_run.sh [SECONDS]      (default 60; env: FUZZ_WORK=dir, CXX=clang++)
#
# tinygltf is Debian's shared library, so it is not instrumented for coverage: the fuzzer
# steers by our code (pre-scan, accessors, conversion) and ASan still checks every access
# our code makes into what tinygltf returns.
set -eu

SECONDS_TO_RUN=${1:-60}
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
"$WORK/fuzz_gltf_loader" "$WORK/corpus" "$WORK/seeds" \
  -dict="$ROOT/fuzz/gltf.dict" \
  -max_total_time="$SECONDS_TO_RUN" \
  -timeout=10 -rss_limit_mb=2048 -malloc_limit_mb=1024 -max_len=65536 \
  -artifact_prefix="$WORK/artifacts/" -print_final_stats=1
