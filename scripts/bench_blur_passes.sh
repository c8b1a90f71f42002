#!/usr/bin/env bash
# Issue-2 benchmark: median frame and per-pass times of the default render at 800x480 with a
# 1024^2 light map and 1, 2 and 4 blur passes, in one run.
# Usage: scripts/bench_blur_passes.sh [BUILD_DIR] [FRAMES]
set -euo pipefail
build=${1:-build}
frames=${2:-12}
out=$(mktemp -d)
for k in 1 2 4; do
  "$build/skinrender" render --lightmap 1024 --blur-passes "$k" --size 800x480 --frames "$frames" \
    --out "$out/k$k.png" --stats-json "$out/k$k.json" 2>/dev/null
done
python3 - "$out" <<'PY'
import json, sys
out = sys.argv[1]
for k in (1, 2, 4):
    d = json.load(open(f"{out}/k{k}.json"))
    if k == 1:
        print(f"GL_RENDERER: {d['gl_renderer']} ({d['platform']}, {d['timing_method']}), light map {d['light_map_format']}")
    passes = ", ".join(f"{n} {ms:.1f}" for n, ms in sorted(d["median_pass_ms"].items()))
    print(f"{k} blur pass(es): median frame {d['median_frame_ms']:.1f} ms; per pass (ms): {passes}")
PY
rm -rf "$out"
