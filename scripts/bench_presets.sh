#!/usr/bin/env bash
# The presets' costs from one run: frame time and light-map memory of
# each generic-mesa preset at 800x480, and scripted quality-switch sequences applied to running
# renders (the frames at which each change took effect).
#
#   bash scripts/bench_presets.sh [BUILD_DIR] [OUT_DIR]
#
# BUILD_DIR holds a built skinrender (default: build); OUT_DIR gets the stats JSON, the switch
# scripts and their logs (default: a new temporary folder). Needs jq.
set -euo pipefail

build=${1:-build}
out=${2:-$(mktemp -d /tmp/bench_presets.XXXXXX)}
skinrender=$build/skinrender
mkdir -p "$out"
[ -x "$skinrender" ] || { echo "bench_presets.sh: $skinrender: not built" >&2; exit 2; }
command -v jq >/dev/null || { echo "bench_presets.sh: needs jq (apt-get install jq)" >&2; exit 2; }

echo "== generic-mesa presets at 800x480, 11 frames each (medians over frames 2..11)"
printf '%-7s %9s %7s %5s %13s %13s %16s %14s\n' preset lightmap format blur gpu_ms_median \
  cpu_ms_median render_target_B light_map_B
for q in low medium high; do
  json=$out/generic-mesa-$q.json
  "$skinrender" render --board generic-mesa --quality "$q" --size 800x480 --frames 11 \
    --out "$out/generic-mesa-$q.png" --stats-json "$json" 2>"$out/generic-mesa-$q.log"
  # light_map_B: the two ping-pong light maps, size^2 texels at 8 (RGBA16F) or 4 (RGBA8) B.
  jq -r --arg q "$q" '
    def median: sort | if length % 2 == 1 then .[length / 2 | floor]
                       else (.[length / 2 - 1] + .[length / 2]) / 2 end;
    (if .light_map_format == "RGBA16F" then 8 else 4 end) as $b
    | [$q, .light_map_size, .light_map_format, .blur_passes,
       (.median_frame_ms * 1000 | round / 1000),
       ([.frames[1:][].cpu_ms] | median * 1000 | round / 1000),
       .render_target_bytes, (2 * .light_map_size * .light_map_size * $b)]
    | @tsv' "$json" | awk -F'\t' '{printf "%-7s %9s %7s %5s %13s %13s %16s %14s\n", $1,$2,$3,$4,$5,$6,$7,$8}'
done
jq -r '"GL_RENDERER: \(.gl_renderer) (\(.gl_version)); platform \(.platform); timing \(.timing_method)"' \
  "$out/generic-mesa-medium.json"

# rpi4: one active-low line; logical 0 selects medium, 1 high; 30 fps, debounce 30 ms.
cat >"$out/rpi4.gpio" <<'EOF'
initial 0
# closes at 100 ms with two bounces: high once quiet for 30 ms (132 ms -> frame 4 at 133 ms)
100 0 1
101 0 0
102 0 1
# opens at 400 ms: medium from 430 ms (frame 13 at 433 ms)
400 0 0
# a 10 ms glitch, shorter than the debounce: no change
600 0 1
610 0 0
EOF
# rk3588: two lines, bit 0 and bit 1; low, medium, high, ultra; 60 fps, debounce 25 ms.
cat >"$out/rk3588.gpio" <<'EOF'
initial 1
# medium (01) -> high (10): bit 0 opens, bit 1 closes 3 ms later and bounces; the in-between
# code 00 (low) never counts. Quiet from 55 ms: frame 5 (83 ms)
50 0 0
53 1 1
54 1 0
55 1 1
# high (10) -> low (00) at 150 ms with a bounce: quiet from 152 ms, frame 11 (183 ms)
150 1 0
151 1 1
152 1 0
# low -> medium (01) at 250 ms: frame 17 (283 ms)
250 0 1
# a 10 ms glitch on bit 1: no change
320 1 1
330 1 0
EOF
for board in rpi4 rk3588; do
  frames=25
  echo "== $board: scripted switch ($out/$board.gpio), 800x480, $frames frames"
  "$skinrender" render --board "$board" --gpio-script "$out/$board.gpio" --size 800x480 \
    --frames "$frames" --out "$out/$board.png" --stats-json "$out/$board.json" \
    2>"$out/$board.log"
  grep -E "preset|quality switch" "$out/$board.log" | sed 's/^skinrender: /  /'
  jq -r '[.frames[] | "\(.frame):\(.preset)"] | "  presets by frame: " + join(" ")' \
    "$out/$board.json"
done
echo "== outputs in $out"
