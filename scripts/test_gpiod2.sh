#!/usr/bin/env bash
# CI's second gpiod build: the quality switch against libgpiod 2.x. Compiles
# ../shared/vendor/libgpiod-2.2.4 into build-gpiod2/prefix (scripts/build_vendor_gpiod2.sh),
# configures build-gpiod2 against it with SKIN_GPIOD_API=2, builds only the switch's targets and
# runs their tests: the 2.x backend on its fake, the real 2.x library on a machine without GPIO
# chips, and the quality switch. The main tree (scripts/test.sh) covers libgpiod 1.6.
# The same tree builds the library shared (-DSKIN_SHARED_LIBRARY=ON, the main tree's is static)
# and runs scripts/test_install.sh on it: the installed libskin-es.so, the example built against
# it through the CMake package and through skin-es.pc, and its exported symbols.
# SKIN_GPIOD2_BUILD_DIR overrides the build folder.
set -euo pipefail
cd "$(dirname "$0")/.."
started_ns=$(date +%s%N)
dir=${SKIN_GPIOD2_BUILD_DIR:-build-gpiod2}
prefix="$PWD/$dir/prefix"
targets=(test_gpiod_v2_backend test_gpiod_real test_quality_switch skinrender skin_es)

bash scripts/build_vendor_gpiod2.sh "$prefix"
# Exported, not passed once: cmake re-runs itself during the build when a glob changes.
export PKG_CONFIG_PATH="$prefix/lib/pkgconfig"
launcher=()
if command -v ccache >/dev/null; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi
cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSKIN_GPIOD_API=2 -DSKIN_SHARED_LIBRARY=ON \
  "${launcher[@]}" |
  grep 'skin-es: libgpiod' || true
cmake --build "$dir" -j"$(nproc)" --target "${targets[@]}"

# The build tree's rpath must lead to the private 2.x library, not the system's 1.6
# (libgpiod.so.2): the two share no soname, but a wrong link would test the wrong library.
# ldd's output is taken whole first: `ldd | grep -q` under pipefail fails when grep exits early
# and ldd, still writing, dies of SIGPIPE.
for exe in "$dir/tests/test_gpiod_real" "$dir/skinrender"; do
  libs=$(ldd "$exe")
  if ! grep -q "$prefix/lib/libgpiod.so.3" <<<"$libs"; then
    echo "test_gpiod2.sh: $exe does not load $prefix/lib/libgpiod.so.3" >&2
    ldd "$exe" | grep gpiod >&2 || true
    exit 1
  fi
done

# ctest knows every test of the tree, built or not: select the suites of the executables built.
suites=$(for t in test_gpiod_v2_backend test_gpiod_real test_quality_switch; do
  "$dir/tests/$t" --gtest_list_tests | sed -n 's/^\([A-Za-z0-9_]*\)\.$/\1/p'
done | sort -u | paste -sd'|')
junit="$PWD/$dir/ctest-junit.xml"
rm -f "$junit"
ctest --test-dir "$dir" -j"$(nproc)" --output-on-failure --timeout 300 --no-tests=error \
  --output-junit "$junit" -R "^($suites)\."
python3 -B tests/check_skips.py "$junit"

"$dir/skinrender" gpio-check --board rpi4 || true  # on CI: no chip, so it reports the fault

# The installed shared library needs the private libgpiod 2.x at run time (the system's is 1.6).
LD_LIBRARY_PATH="$prefix/lib" bash scripts/test_install.sh "$dir"
elapsed_ms=$((($(date +%s%N) - started_ns) / 1000000))
printf 'test_gpiod2.sh: libgpiod 2 tree built and tested in %d.%03d s\n' \
  $((elapsed_ms / 1000)) $((elapsed_ms % 1000))
