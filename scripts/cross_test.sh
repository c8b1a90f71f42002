#!/usr/bin/env bash
# Cross-builds skin-es for a board architecture with Debian multiarch and runs its CPU tests under
# qemu user emulation (no binfmt_misc needed: CMake and the tests call qemu-*-static themselves):
#   scripts/cross_test.sh arm64   aarch64 boards: the CPU unit tests, then one small headless EGL
#                                 render on the target's Mesa compared with the native render
#   scripts/cross_test.sh armhf   32-bit Raspberry Pi OS (size_t is 32 bits): the CPU unit tests,
#                                 the loader's 32-bit bounds arithmetic and hostile files above all
# Steps: deps (idempotent; refuses an apt plan that would remove an installed package, so the
# native build keeps working), configure, build (only the targets the tests need), check (every
# built program is for the target), test, and for arm64 render. Each step prints one line with
# its seconds; any failure exits non-zero. SKIN_CROSS_BUILD_DIR overrides build-ARCH; the
# native skinrender of the comparison is SKIN_NATIVE_SKINRENDER, else build-test/skinrender
# (scripts/test.sh's tree), else one built into build-ARCH/native.
set -euo pipefail
cd "$(dirname "$0")/.."

arch=${1:-}
case "$arch" in
  arm64)
    triplet=aarch64-linux-gnu
    machine=AArch64
    ;;
  armhf)
    triplet=arm-linux-gnueabihf
    machine=ARM
    ;;
  *)
    echo "usage: scripts/cross_test.sh arm64|armhf" >&2
    exit 2
    ;;
esac
dir=${SKIN_CROSS_BUILD_DIR:-build-$arch}
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
total_start=$SECONDS

# step NAME COMMAND...: runs the command, then one line with its seconds; a failure ends the run.
step() {
  local name=$1
  shift
  local start=$SECONDS
  if "$@"; then
    echo "cross_test $arch: $name ok in $((SECONDS - start)) s"
  else
    local rc=$?
    echo "cross_test $arch: $name FAILED (exit $rc) after $((SECONDS - start)) s" >&2
    exit 1
  fi
}

# The target's -dev packages of scripts/install_deps.sh (the architecture-independent ones,
# glm, CLI11, nlohmann-json and python3-glad, come from the native list), Mesa's EGL and
# llvmpipe for arm64's render, and the cross compiler and emulator.
packages=(crossbuild-essential-"$arch" qemu-user-static)
target_dev=(libegl-dev libgles-dev libtinygltf-dev libstb-dev libgpiod-dev libdrm-dev libgbm-dev
            libudev-dev libgtest-dev)
if [ "$arch" = arm64 ]; then target_dev+=(libegl-mesa0 libgl1-mesa-dri libosmesa6-dev); fi
for p in "${target_dev[@]}"; do packages+=("$p:$arch"); done

install_deps() {
  bash scripts/install_deps.sh  # the native set: glad, python3, the arch-independent headers
  if ! dpkg --print-foreign-architectures | grep -qx "$arch"; then
    $SUDO dpkg --add-architecture "$arch"
  fi
  local missing=() p
  for p in "${packages[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  echo "cross_test $arch: installing ${missing[*]}"
  $SUDO apt-get update -qq
  # Multiarch -dev packages of one version must match the native ones (Multi-Arch: same), and a
  # plan that would rather remove a native package breaks the native build: refuse it.
  local plan
  plan=$(apt-get install -s --no-install-recommends "${missing[@]}" 2>&1) || {
    echo "$plan" | grep -E '^(E:| )' >&2
    echo "cross_test $arch: apt cannot resolve ${missing[*]}" >&2
    return 1
  }
  local removals
  removals=$(echo "$plan" | awk '/^Remv /{print $2}' | tr '\n' ' ')
  if [ -n "$removals" ]; then
    echo "cross_test $arch: refusing: installing the $arch packages would remove $removals" >&2
    return 1
  fi
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends \
    "${missing[@]}" >/dev/null
}

# Release (-O3, no debug info): the cheapest compile that still runs the code as shipped; the
# per-header compile checks are the native build's job.
configure() {
  cmake -S . -B "$dir" -DCMAKE_TOOLCHAIN_FILE="$PWD/cmake/toolchains/$triplet.cmake" \
    -DCMAKE_BUILD_TYPE=Release -DSKIN_CHECK_HEADERS=OFF -DSKIN_WITH_OSMESA="$with_osmesa" >/dev/null
}

# The CPU test binaries (one ctest label each): checked arithmetic; the glTF loader (its 32-bit
# accessor bounds included) and hostile files through skinrender; board files and `render
# --board` on hostile ones; the quality switch and the libgpiod backend against its fake; the
# blur fit; the frame plan; image files and the tone map.
test_targets=(test_checked_arithmetic test_gltf_loader test_hostile_inputs test_board_config
              test_board_cli test_quality_switch test_gpiod_backend test_blur_kernel
              test_frame_plan test_image_io test_tone_map)
build() {
  cmake --build "$dir" -j"$(nproc)" --target skinrender "${test_targets[@]}"
}

check_machine() {
  local f bad=0
  for f in "$dir/skinrender" "${test_targets[@]/#/$dir/tests/}"; do
    if ! readelf -h "$f" 2>/dev/null | grep -q "Machine: *$machine\$"; then
      echo "cross_test $arch: $f is not an $machine program" >&2
      bad=1
    fi
  done
  return $bad
}

run_tests() {
  local labels
  labels="^($(IFS='|'; echo "${test_targets[*]}"))\$"
  ctest --test-dir "$dir" -L "$labels" -j"$(nproc)" --output-on-failure --timeout 600 \
    --no-tests=error 2>&1 | tee "$dir/cross_ctest.log" | grep -E "tests passed|FAILED|Failed|\*\*\*" || true
  grep -q "100% tests passed" "$dir/cross_ctest.log"
}

native_skinrender() {
  if [ -n "${SKIN_NATIVE_SKINRENDER:-}" ]; then
    echo "$SKIN_NATIVE_SKINRENDER"
  elif [ -x build-test/skinrender ]; then
    echo "$PWD/build-test/skinrender"
  else
    cmake -S . -B "$dir/native" -DCMAKE_BUILD_TYPE=Release -DSKIN_CHECK_HEADERS=OFF \
      -DSKIN_BUILD_TESTS=OFF >/dev/null
    cmake --build "$dir/native" -j"$(nproc)" --target skinrender >/dev/null
    echo "$PWD/$dir/native/skinrender"
  fi
}

# One small frame of the built-in head through headless EGL on the target's Mesa (llvmpipe,
# its JIT running under qemu; softpipe if that fails), the same command natively, and how far
# the two differ per channel in 8-bit steps. llvmpipe's code differs between the two machines
# (128- against 256-bit vectors, fused multiply-adds), so they are not bit-equal: measured on
# Debian 12 / Mesa 22.3.6, max 2 and mean 0.09 steps; more than 4 or 0.25 fails.
# The preset's own maps (medium: 2048² shadow maps, a 1024² light map) but no MSAA: under
# qemu-aarch64 7.2, the target's llvmpipe (Mesa 22.3.6) crashes with SIGSEGV inside its JIT'd
# fragment code whenever it draws into a multisampled renderbuffer (llvmpipe has only 4x). Not
# ours: a 100-line GLES program with nothing of skin-es (EGL surfaceless, a 4x RGBA8 + depth
# renderbuffer, one triangle, a resolve blit) crashes at the same call site in swrast_dri.so, with
# LP_NUM_THREADS=0 too and under -cpu cortex-a72; the same program and skinrender's 4x frame run
# natively; softpipe has no MSAA to compare. Every other setting of the preset renders here.
render_args=(render --platform egl --size 160x120 --frames 1 --msaa 1)
render_compare() {
  local native out="$dir/cross_render"
  mkdir -p "$out"
  native=$(native_skinrender)
  if ! "$dir/skinrender-emulated" "${render_args[@]}" --out "$out/$arch.png" 2>"$out/$arch.log"; then
    cat "$out/$arch.log" >&2
    echo "cross_test $arch: llvmpipe failed under qemu; trying softpipe" >&2
    LIBGL_ALWAYS_SOFTWARE=1 GALLIUM_DRIVER=softpipe "$dir/skinrender-emulated" "${render_args[@]}" \
      --out "$out/$arch.png" 2>"$out/$arch.log" || { cat "$out/$arch.log" >&2; return 1; }
  fi
  "$native" "${render_args[@]}" --out "$out/native.png" 2>"$out/native.log" ||
    { cat "$out/native.log" >&2; return 1; }
  echo "cross_test $arch: $arch: $(grep -o 'GL_RENDERER.*' "$out/$arch.log")"
  echo "cross_test $arch: native: $(grep -o 'GL_RENDERER.*' "$out/native.log")"
  python3 -B - "$out/$arch.png" "$out/native.png" <<'EOF'
# PNG decoding with the standard library only (8-bit RGB/RGBA, not interlaced: what
# skinrender writes), then the per-channel max and mean absolute difference.
import struct, sys, zlib

def read_png(path):
    data = open(path, "rb").read()
    assert data[:8] == b"\x89PNG\r\n\x1a\n", path + ": not a PNG"
    at, idat = 8, b""
    while at < len(data):
        length, kind = struct.unpack(">I4s", data[at:at + 8])
        body = data[at + 8:at + 8 + length]
        if kind == b"IHDR":
            width, height, depth, colour, _, _, interlace = struct.unpack(">IIBBBBB", body)
            assert depth == 8 and colour in (2, 6) and interlace == 0, path + ": unsupported PNG"
            channels = 3 if colour == 2 else 4
        elif kind == b"IDAT":
            idat += body
        at += 12 + length
    raw, stride = zlib.decompress(idat), width * channels
    rows, previous = [], bytearray(stride)
    for y in range(height):
        kind, line = raw[y * (stride + 1)], bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for x in range(stride):
            a = line[x - channels] if x >= channels else 0
            b = previous[x]
            c = previous[x - channels] if x >= channels else 0
            if kind == 1: line[x] = (line[x] + a) & 255
            elif kind == 2: line[x] = (line[x] + b) & 255
            elif kind == 3: line[x] = (line[x] + (a + b) // 2) & 255
            elif kind == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[x] = (line[x] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append(line)
        previous = line
    return width, height, channels, rows

wa, ha, ca, a = read_png(sys.argv[1])
wb, hb, cb, b = read_png(sys.argv[2])
if (wa, ha) != (wb, hb):
    sys.exit(f"render sizes differ: {wa}x{ha} and {wb}x{hb}")
channels, too_far = min(ca, cb, 3), []
for ch, name in zip(range(channels), "RGB"):
    diffs = [abs(ra[x * ca + ch] - rb[x * cb + ch]) for ra, rb in zip(a, b) for x in range(wa)]
    changed, worst, mean = sum(d > 0 for d in diffs), max(diffs), sum(diffs) / len(diffs)
    print(f"cross_test: {name}: max |emulated - native| {worst}, mean {mean:.3f} (8-bit steps),"
          f" {changed} of {len(diffs)} pixels differ")
    if worst > 4 or mean > 0.25:
        too_far.append(name)
if too_far:
    sys.exit(f"cross_test: the emulated render differs from the native one in {', '.join(too_far)}"
             " by more than 4 steps at a pixel or 0.25 on average")
EOF
}

with_osmesa=OFF
if [ "$arch" = arm64 ]; then with_osmesa=ON; fi
step deps install_deps
step configure configure
step build build
step check check_machine
step test run_tests
if [ "$arch" = arm64 ]; then step render render_compare; fi
echo "cross_test $arch: all steps ok in $((SECONDS - total_start)) s"
