#!/usr/bin/env bash
# Sets up, builds and runs every test on both headless platforms (EGL and OSMesa, Mesa's
# llvmpipe). `--sanitize` builds with AddressSanitizer + UndefinedBehaviorSanitizer into
# build-asan/ instead.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
dir=build-test
flags=(-DCMAKE_BUILD_TYPE=RelWithDebInfo)
if [ "${1:-}" = "--sanitize" ]; then
  dir=build-asan
  flags=(-DCMAKE_BUILD_TYPE=Debug -DSKIN_SANITIZE=ON)
  # llvmpipe's JIT and Mesa's caches keep allocations alive until exit: leak reports there are
  # the driver's, not ours (our GL objects are counted by the tests themselves).
  export ASAN_OPTIONS=detect_leaks=0:abort_on_error=1
  export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
fi
cmake -S . -B "$dir" "${flags[@]}" >/dev/null
cmake --build "$dir" -j"$(nproc)"
ctest --test-dir "$dir" -j"$(nproc)" --output-on-failure --timeout 600
