#!/usr/bin/env bash
# Sets up, builds and runs every test on both headless platforms (EGL and OSMesa, Mesa's
# llvmpipe). `--sanitize` builds with AddressSanitizer + UndefinedBehaviorSanitizer into
# build-asan/ instead. `--lsan-soak` reuses that tree for LeakSanitizer on the kiosk's
# long-running tests (the soak, SIGTERM and SIGHUP) and a canary leak that must be reported.
# SKIN_BUILD_DIR overrides the build folder (for a second checkout or a tree of one's own).
# With CI=true (.ci/run sets it) a skipped test not listed in tests/allowed_skips.txt fails.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
mode="${1:-}"
dir=${SKIN_BUILD_DIR:-build-test}
# /usr: the prefix the .deb installs to (scripts/package_test.sh packages this tree; the unit's
# ExecStart and skinrender's boards folder name the prefix).
flags=(-DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_INSTALL_PREFIX=/usr)
targets=()
select=()
if [ "$mode" = "--sanitize" ] || [ "$mode" = "--lsan-soak" ]; then
  dir=${SKIN_BUILD_DIR:-build-asan}
  flags=(-DCMAKE_BUILD_TYPE=Debug -DSKIN_SANITIZE=ON)
  export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
fi
if [ "$mode" = "--sanitize" ]; then
  # llvmpipe's JIT and Mesa's caches keep allocations alive until exit, so a leak report from
  # the whole suite is mostly the driver's. --lsan-soak checks leaks where they matter, with
  # the driver's leaks suppressed by library. The canary needs leak detection, so it is skipped here.
  export ASAN_OPTIONS=detect_leaks=0:abort_on_error=1
  # Every test runs under the sanitizers once. The heaviest GL suites (whole-head renders of every
  # board and preset, the bench, the extremes) run on EGL only: on OSMesa they drive the same C++
  # through the same passes, and the OSMesa-specific code (context, capabilities, the GL 4.5 core
  # paths, the kiosk loop, the API) keeps its tests here. The CPU reference's convergence study is
  # left to the main run (ReferenceRenderer and ReferenceCommand cover that code here). This
  # keeps about 5 minutes of CI for the cross builds; `ctest --test-dir build-asan` runs all.
  osmesa_heavy='EveryShippedBoard|BenchAccuracy|BenchRun|BenchSweep|PresetSwitchTest|'
  osmesa_heavy+='PreintegratedSphereTest|WholeFrameTest|TemporalStability|ExtremesTest|'
  osmesa_heavy+='AmbientFinalPassTest'
  select=(-E "^((egl|osmesa)\.LsanCanary\.|osmesa\.($osmesa_heavy)[./]|ReferenceConvergence\.)")
elif [ "$mode" = "--lsan-soak" ]; then
  # tests/lsan_mesa.supp names only Mesa's libraries. The LsanCanary tests fail the step when
  # leak detection is off or the suppressions would hide a leak from our code.
  export ASAN_OPTIONS=detect_leaks=1:abort_on_error=0
  export LSAN_OPTIONS="suppressions=$PWD/tests/lsan_mesa.supp:print_suppressions=1"
  targets=(--target test_kiosk skinrender)
  select=(-R '^(egl|osmesa)\.(KioskTest\.(Soak|Sigterm|Sighup)|LsanCanary\.)')
fi
cmake -S . -B "$dir" "${flags[@]}" >/dev/null
cmake --build "$dir" "${targets[@]}" -j"$(nproc)"
# No test selected is an error, not a pass; every skip is then printed with its reason, and with
# CI=true a skip that tests/allowed_skips.txt does not list fails the run.
junit="$PWD/$dir/ctest-junit.xml"
rm -f "$junit"
ctest --test-dir "$dir" -j"$(nproc)" --output-on-failure --timeout 600 --no-tests=error \
  --output-junit "$junit" "${select[@]}"
python3 -B tests/check_skips.py "$junit"
