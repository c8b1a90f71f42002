#!/usr/bin/env bash
# The library as an integrator gets it: installs a built tree into a temporary prefix, then
# builds examples/embed_head against the installed CMake package (find_package(skin-es)) and,
# once more, from skin-es.pc alone, runs both headless (each checks its own frame) and checks
# the installed library's symbols. Usage: scripts/test_install.sh [BUILD_DIR] (default
# build-test). CTest runs it on the tree it tests (tests/api.cmake).
set -euo pipefail
cd "$(dirname "$0")/.."
build=$(cd "${1:-build-test}" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
step() {
  local name=$1
  shift
  local start=$SECONDS
  if ! "$@" > "$work/step.log" 2>&1; then
    cat "$work/step.log"
    echo "test_install: FAILED: $name"
    exit 1
  fi
  echo "test_install: $name ($((SECONDS - start)) s)"
}
prefix="$work/prefix"
step "cmake --install into a temporary prefix" cmake --install "$build" --prefix "$prefix"
library=$(find "$prefix" -name 'libskin-es.a' -o -name 'libskin-es.so' | head -n 1)
pc_dir=$(dirname "$(find "$prefix" -name skin-es.pc | head -n 1)")
test -n "$library" -a -f "$pc_dir/skin-es.pc" || { echo "test_install: no library or .pc installed"; exit 1; }
export LD_LIBRARY_PATH="$(dirname "$library")${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"

step "configure examples/embed_head with find_package(skin-es)" \
  cmake -S examples/embed_head -B "$work/example" -DCMAKE_PREFIX_PATH="$prefix" \
  -DCMAKE_BUILD_TYPE=Release
step "build it" cmake --build "$work/example" -j"$(nproc)"
step "run it (CMake package)" "$work/example/embed_head" "$work/cmake.ppm"
tail -n 1 "$work/step.log"

step "build it from skin-es.pc" bash -c "g++ -std=c++17 -O1 examples/embed_head/main.cpp \
  \$(PKG_CONFIG_PATH='$pc_dir' pkg-config --cflags --libs skin-es glesv2) -o '$work/pc_embed'"
step "run it (pkg-config)" "$work/pc_embed" "$work/pc.ppm"
tail -n 1 "$work/step.log"
cmp -s "$work/cmake.ppm" "$work/pc.ppm" || { echo "test_install: the two builds drew different frames"; exit 1; }

step "symbols of the installed library" python3 -B tests/check_library_symbols.py "$library"
tail -n 1 "$work/step.log"
echo "test_install: passed"
