#!/usr/bin/env bash
# Builds the two .debs from a configured build tree (skin-es: the program, boards, unit and udev
# rule; skin-es-dev: the library, headers, CMake package and .pc), installs skin-es as a board
# image would (apt-get install ./skin-es_*.deb, as root), checks what it installed and runs it
# from there, installs skin-es-dev and builds and runs examples/embed_head against /usr, then
# purges both and checks that nothing is left. Usage: scripts/package_test.sh [BUILD_DIR]
# (default build-test, the tree scripts/test.sh builds). The package installs to /usr, so a tree
# configured for another prefix is reconfigured with CMAKE_INSTALL_PREFIX=/usr first (the unit's
# ExecStart and the boards folder compiled into skinrender name the prefix; only
# board_catalog.cpp is recompiled, the rest relinked). Each step prints its seconds.
set -euo pipefail
cd "$(dirname "$0")/.."
source_dir=$PWD
build_dir=$(realpath -m "${1:-build-test}")
if [ "$(id -u)" -ne 0 ]; then  # it installs and purges a package
  command -v sudo >/dev/null || { echo "package_test: must run as root (no sudo)" >&2; exit 1; }
  exec sudo -E bash "$0" "$@"
fi
if [ ! -f "$build_dir/CMakeCache.txt" ]; then
  echo "package_test: $build_dir is not a configured build tree (run scripts/test.sh first)" >&2
  exit 1
fi

work=$(mktemp -d /tmp/skin_package_test.XXXXXX)
installed=false
cleanup() {
  # A failed run must not leave the package on the machine (later test runs would find its
  # boards folder).
  if $installed; then
    DEBIAN_FRONTEND=noninteractive apt-get purge -y -qq skin-es skin-es-dev >/dev/null 2>&1 || true
  fi
  rm -rf "$work"
}
trap cleanup EXIT

step_name=""
step_start=0
seconds_since() { awk -v start="$1" -v now="$(date +%s.%N)" 'BEGIN { print now - start }'; }
step() {
  step_end
  step_name=$1
  step_start=$(date +%s.%N)
  echo "== $step_name"
}
step_end() {
  if [ -n "$step_name" ]; then
    printf 'package_test: %-40s %6.1f s\n' "$step_name" "$(seconds_since "$step_start")"
  fi
  step_name=""
}
fail() {
  echo "package_test: FAILED in '$step_name': $*" >&2
  exit 1
}
total_start=$(date +%s.%N)

step "configure for /usr and build"
prefix=$(sed -n 's/^CMAKE_INSTALL_PREFIX:PATH=//p' "$build_dir/CMakeCache.txt")
if [ "$prefix" != "/usr" ]; then
  echo "package_test: $build_dir has CMAKE_INSTALL_PREFIX=$prefix: reconfiguring for /usr"
  cmake -S "$source_dir" -B "$build_dir" -DCMAKE_INSTALL_PREFIX=/usr >/dev/null
fi
if grep -q '^SKIN_SANITIZE:BOOL=ON' "$build_dir/CMakeCache.txt"; then
  fail "$build_dir is a sanitizer build; package a normal one"
fi
# Everything: cpack's preinstall builds the whole tree anyway (tests included, when the tree has
# them); a tree configured with -DSKIN_BUILD_TESTS=OFF packages without building the tests.
cmake --build "$build_dir" -j"$(nproc)" >/dev/null

step "cpack -G DEB"
rm -f "$build_dir"/skin-es_*.deb "$build_dir"/skin-es-dev_*.deb
(cd "$build_dir" && cpack -G DEB >"$work/cpack.log" 2>&1) || { cat "$work/cpack.log"; fail "cpack"; }
debs=("$build_dir"/skin-es_*.deb)
if [ ${#debs[@]} -ne 1 ] || [ ! -f "${debs[0]}" ]; then fail "expected one skin-es_*.deb in $build_dir"; fi
deb=${debs[0]}
dev_debs=("$build_dir"/skin-es-dev_*.deb)
if [ ${#dev_debs[@]} -ne 1 ] || [ ! -f "${dev_debs[0]}" ]; then
  fail "expected one skin-es-dev_*.deb in $build_dir"
fi
dev_deb=${dev_debs[0]}
for d in "$deb" "$dev_deb"; do
  echo "package_test: $(basename "$d") ($(du -h "$d" | cut -f1))"
  dpkg-deb -f "$d" Package Version Architecture Section Depends Recommends
done
# The split: the board image's package holds no headers or static library, -dev holds them.
# (The listings are taken whole first: `dpkg-deb -c | grep -q` under pipefail fails when grep
# exits early and dpkg-deb, still writing, dies of SIGPIPE.)
runtime_files=$(dpkg-deb -c "$deb")
dev_files=$(dpkg-deb -c "$dev_deb")
grep -E '/usr/include/|\.a$|/cmake/|\.pc$' <<<"$runtime_files" && fail "skin-es holds development files"
for f in ./usr/include/skin/skin.hpp ./usr/include/skin/version.hpp ./usr/include/skin/export.hpp \
  ./usr/lib/"$(dpkg-architecture -qDEB_HOST_MULTIARCH)"/pkgconfig/skin-es.pc \
  ./usr/share/doc/skin-es-dev/copyright ./usr/share/doc/skin-es-dev/changelog.gz; do
  grep -q " $f\$" <<<"$dev_files" || fail "skin-es-dev lacks $f"
done
grep -qE '/libskin-es\.(a|so)$' <<<"$dev_files" || fail "skin-es-dev lacks the library"
grep -q '/cmake/skin-es/skin-esConfig.cmake$' <<<"$dev_files" || fail "skin-es-dev lacks skin-esConfig.cmake"

step "lintian"
# Errors fail; warnings are printed (today one: skinrender has no manual page).
lintian --fail-on error "$deb" "$dev_deb" || fail "lintian reports errors"

step "apt-get install ./$(basename "$deb")"
for p in skin-es skin-es-dev; do
  if dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    fail "$p is already installed on this machine; purge it first"
  fi
done
cp "$deb" "$work/"
installed=true
(cd "$work" && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "./$(basename "$deb")" \
  >"$work/apt.log" 2>&1) || { cat "$work/apt.log"; fail "apt-get install"; }

step "installed files and user"
unit=/usr/lib/systemd/system/skinrender-kiosk.service
for f in /usr/bin/skinrender "$unit" /usr/lib/udev/rules.d/60-skin-es-gpio.rules \
  /usr/share/skin-es/boards/generic-mesa.json /usr/share/skin-es/boards/README.md \
  /usr/share/doc/skin-es/copyright /usr/share/doc/skin-es/changelog.gz; do
  [ -f "$f" ] || fail "$f is missing"
done
[ -x /usr/bin/skinrender ] || fail "/usr/bin/skinrender is not executable"
for board in "$source_dir"/board_configs/*.json; do
  cmp -s "$board" "/usr/share/skin-es/boards/$(basename "$board")" ||
    fail "/usr/share/skin-es/boards/$(basename "$board") differs from board_configs/"
done
grep -q '^ExecStart=/usr/bin/skinrender kiosk ' "$unit" || fail "$unit: ExecStart is not /usr/bin/skinrender"
grep -q '^User=skin-es$' "$unit" || fail "$unit: no User=skin-es"
grep -q 'GROUP="skin-es"' /usr/lib/udev/rules.d/60-skin-es-gpio.rules || fail "udev rule: no skin-es group"
getent passwd skin-es >/dev/null || fail "no skin-es user"
getent group skin-es >/dev/null || fail "no skin-es group"
for group in video render; do
  if getent group "$group" >/dev/null; then
    id -nG skin-es | tr ' ' '\n' | grep -qx "$group" || fail "skin-es is not in $group"
  fi
done
echo "package_test: skin-es is $(id skin-es)"
if systemctl is-enabled skinrender-kiosk.service >/dev/null 2>&1; then
  fail "the package enabled the unit (it must not)"
fi

step "skinrender boards (installed)"
mkdir -p "$work/elsewhere"
cd "$work/elsewhere"
/usr/bin/skinrender boards >"$work/boards.txt" 2>&1 || { cat "$work/boards.txt"; fail "boards"; }
grep -q '^  from /usr/share/skin-es/boards/generic-mesa.json (shadows built in)$' "$work/boards.txt" ||
  { cat "$work/boards.txt"; fail "boards does not list the installed folder's generic-mesa"; }

step "skinrender render --platform egl 160x120"
/usr/bin/skinrender render --platform egl --size 160x120 --out "$work/elsewhere/OUT.png" \
  >"$work/render.log" 2>&1 || { cat "$work/render.log"; fail "render"; }
[ -f "$work/elsewhere/OUT.png" ] || fail "render wrote no OUT.png"
size=$(python3 -c 'import struct,sys; d=open(sys.argv[1],"rb").read(24); assert d[:8]==b"\x89PNG\r\n\x1a\n" and d[12:16]==b"IHDR"; print("%dx%d" % struct.unpack(">II", d[16:24]))' "$work/elsewhere/OUT.png") ||
  fail "OUT.png is not a PNG"
[ "$size" = "160x120" ] || fail "OUT.png is $size, not 160x120"
echo "package_test: OUT.png is a ${size} PNG"

step "systemd-analyze verify (installed unit)"
verify=$(systemd-analyze verify "$unit" 2>&1) || { echo "$verify"; fail "verify"; }
[ -z "$verify" ] || { echo "$verify"; fail "verify warns"; }

step "skinrender selftest"
/usr/bin/skinrender selftest || fail "selftest"
cd "$source_dir"

step "apt-get install ./$(basename "$dev_deb")"
cp "$dev_deb" "$work/"
(cd "$work" && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "./$(basename "$dev_deb")" \
  >"$work/apt-dev.log" 2>&1) || { cat "$work/apt-dev.log"; fail "apt-get install skin-es-dev"; }

step "examples/embed_head against /usr (find_package)"
cmake -S "$source_dir/examples/embed_head" -B "$work/example" -DCMAKE_BUILD_TYPE=Release \
  >"$work/example.log" 2>&1 || { cat "$work/example.log"; fail "configure the example"; }
grep -q "skin-es_DIR:PATH=/usr/lib/" "$work/example/CMakeCache.txt" ||
  fail "the example did not find skin-es under /usr/lib"
cmake --build "$work/example" -j"$(nproc)" >>"$work/example.log" 2>&1 ||
  { cat "$work/example.log"; fail "build the example"; }
"$work/example/embed_head" "$work/embed.ppm" >"$work/embed.log" 2>&1 ||
  { cat "$work/embed.log"; fail "run the example"; }
tail -n 1 "$work/embed.log"

step "apt-get purge skin-es skin-es-dev"
DEBIAN_FRONTEND=noninteractive apt-get purge -y -qq skin-es skin-es-dev >"$work/purge.log" 2>&1 ||
  { cat "$work/purge.log"; fail "apt-get purge"; }
installed=false
for p in skin-es skin-es-dev; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "installed" && fail "$p is still installed"
done
for f in /usr/bin/skinrender "$unit" /usr/lib/udev/rules.d/60-skin-es-gpio.rules \
  /usr/share/skin-es /usr/share/doc/skin-es /usr/include/skin /usr/share/doc/skin-es-dev \
  /usr/lib/"$(dpkg-architecture -qDEB_HOST_MULTIARCH)"/cmake/skin-es; do
  [ ! -e "$f" ] || fail "$f is left after purge"
done
getent passwd skin-es >/dev/null && fail "the skin-es user is left after purge"
getent group skin-es >/dev/null && fail "the skin-es group is left after purge"
step_end

printf 'package_test: %-40s %6.1f s\n' "total" "$(seconds_since "$total_start")"
echo "package_test: passed"
