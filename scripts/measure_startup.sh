#!/usr/bin/env bash
# Start-up time with the program-binary cache cold and warm (issue 14, item 5).
#
#   scripts/measure_startup.sh [BUILD_DIR] [RUNS]        (defaults: build, 5)
#
# Each start-up is one process: context, the built-in head, a Renderer, one small frame. Three
# states, interleaved RUNS times, medians of wall time printed with GL_RENDERER:
#   cold       an empty program cache and an empty Mesa shader cache (first boot after install)
#   mesa-warm  no program cache, Mesa's own shader cache primed (what Mesa gives by itself)
#   warm       both primed (every later boot of the kiosk)
# Mesa's cache is put in a folder of the script's (MESA_SHADER_CACHE_DIR), so the user's is
# neither used nor touched. On Mesa, GL_NUM_PROGRAM_BINARY_FORMATS is 1 only while that cache
# is on (MESA_SHADER_CACHE_DISABLE=true gives 0: the program cache is then never used).
#
# Environment:
#   PLATFORM=egl|osmesa   the headless platform (default egl)
#   STARTUP_COMMAND=skinrender|probe
#       skinrender: `skinrender render --size 64x64 --frames 1 --program-cache DIR` (needs the
#       command to have --program-cache); probe: BUILD_DIR/tests/startup_probe, which builds the
#       same Renderer (64x64) in its own process. Default: skinrender when its `render --help`
#       lists --program-cache, else probe.
set -euo pipefail

build=${1:-build}
runs=${2:-5}
platform=${PLATFORM:-egl}
skinrender="$build/skinrender"
probe="$build/tests/startup_probe"

mode=${STARTUP_COMMAND:-}
if [[ -z "$mode" ]]; then
  if [[ -x "$skinrender" ]] && "$skinrender" render --help 2>/dev/null | grep -q -- '--program-cache'; then
    mode=skinrender
  else
    mode=probe
  fi
fi
case "$mode" in
  skinrender) [[ -x "$skinrender" ]] || { echo "measure_startup: $skinrender: not built" >&2; exit 2; } ;;
  probe) [[ -x "$probe" ]] || { echo "measure_startup: $probe: not built (cmake --build $build --target startup_probe)" >&2; exit 2; } ;;
  *) echo "measure_startup: STARTUP_COMMAND=$mode: use skinrender or probe" >&2; exit 2 ;;
esac

work=$(mktemp -d /tmp/skin-startup-XXXXXX)
trap 'rm -rf "$work"' EXIT

# start_up MESA_CACHE_DIR [PROGRAM_CACHE_DIR]: runs one start-up, prints its wall time in ms;
# the command's own output goes to $work/last.log.
start_up() {
  local mesa_cache=$1 program_cache=${2:-}
  local args
  if [[ "$mode" == skinrender ]]; then
    args=("$skinrender" render --platform "$platform" --size 64x64 --frames 1 --out "$work/out.png")
    [[ -n "$program_cache" ]] && args+=(--program-cache "$program_cache")
  else
    args=("$probe" "$platform")
    [[ -n "$program_cache" ]] && args+=("$program_cache")
  fi
  local t0 t1
  t0=$(date +%s%N)
  if ! MESA_SHADER_CACHE_DIR="$mesa_cache" "${args[@]}" >"$work/last.log" 2>&1; then
    echo "measure_startup: ${args[*]} failed:" >&2
    cat "$work/last.log" >&2
    exit 1
  fi
  t1=$(date +%s%N)
  echo $(((t1 - t0) / 1000000))
}

# probe_field NAME: the probe's last value of NAME (its programs + first frame, without the
# context and the head's generation, which no cache changes).
probe_field() { sed -n "s/.*\t$1=\([0-9.]*\).*/\1/p" "$work/last.log"; }

median() { sort -n | awk '{ v[NR] = $1 } END { print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2 }'; }

# Priming: the warm states' caches filled by one start-up each.
start_up "$work/mesa-warm" >/dev/null
start_up "$work/mesa-both" "$work/programs-warm" >/dev/null
if [[ "$mode" == probe ]]; then
  renderer=$(sed -n 's/^renderer=\([^\t]*\)\t.*/\1/p' "$work/last.log")
  formats=$(sed -n 's/.*\tformats=\([0-9]*\)\t.*/\1/p' "$work/last.log")
else
  renderer=$(sed -n 's/.*GL_RENDERER \(.*\)$/\1/p' "$work/last.log" | head -1)
  formats="?"
fi

: >"$work/cold"; : >"$work/mesa-warm-times"; : >"$work/warm"
: >"$work/cold.r"; : >"$work/mesa-warm-times.r"; : >"$work/warm.r"
for ((i = 1; i <= runs; i++)); do
  start_up "$work/mesa-cold-$i" "$work/programs-cold-$i" >>"$work/cold"
  [[ "$mode" == probe ]] && probe_field renderer_and_frame_ms >>"$work/cold.r"
  start_up "$work/mesa-warm" >>"$work/mesa-warm-times"
  [[ "$mode" == probe ]] && probe_field renderer_and_frame_ms >>"$work/mesa-warm-times.r"
  start_up "$work/mesa-both" "$work/programs-warm" >>"$work/warm"
  [[ "$mode" == probe ]] && probe_field renderer_and_frame_ms >>"$work/warm.r"
  if [[ "$mode" == probe ]] && ! grep -q $'\tmisses=0\t' "$work/last.log"; then
    echo "measure_startup: a warm start-up compiled: $(cat "$work/last.log")" >&2
  fi
done

echo "GL_RENDERER: $renderer (platform $platform, via $mode, program binary formats: $formats)"
echo "start-up, median of $runs interleaved runs (ms): cold $(median <"$work/cold")," \
  "mesa-warm $(median <"$work/mesa-warm-times"), warm $(median <"$work/warm")"
echo "  cold:      $(tr '\n' ' ' <"$work/cold")"
echo "  mesa-warm: $(tr '\n' ' ' <"$work/mesa-warm-times")"
echo "  warm:      $(tr '\n' ' ' <"$work/warm")"
if [[ "$mode" == probe ]]; then
  echo "Renderer construction + first frame only, medians (ms): cold $(median <"$work/cold.r")," \
    "mesa-warm $(median <"$work/mesa-warm-times.r"), warm $(median <"$work/warm.r")"
fi
