#!/usr/bin/env bash
# Issue-3 benchmark: what culling and distance LOD save, as ratios measured side by side in one
# run (default head, 800x480, 1024^2 light map, generic-mesa high preset otherwise).
#   texture-space time, front view: culled / --no-cull
#   frame time, far view: texture-space (light map reused) / plain
#   texture-space time, head off-screen (camera looking away)
# Usage: scripts/bench_culling.sh [BUILD_DIR] [FRAMES]
set -euo pipefail
build=${1:-build}
frames=${2:-12}
out=$(mktemp -d)
run() {  # name, extra args...
  local name=$1
  shift
  "$build/skinrender" render --quality high --lightmap 1024 --size 800x480 --frames "$frames" \
    --out "$out/$name.png" --stats-json "$out/$name.json" "$@" 2>/dev/null
}
run front
run front_nocull --no-cull
run far --camera-distance 14
run far_plain --camera-distance 14 --technique plain
run away --camera-look-away
python3 - "$out" <<'PY'
import json, statistics, sys
out = sys.argv[1]
def load(name):
    return json.load(open(f"{out}/{name}.json"))
def median_of(name, passes=None):
    """Median over frames 2..N (the first compiles shaders) of the GPU time of `passes`, or,
    with passes=None, of the whole frame's wall time up to glFinish (robust where a driver
    credits queued work to whichever pass flushes it)."""
    d = load(name)
    values = []
    for f in d["frames"][1:]:
        if passes is None:
            values.append(f["cpu_ms"])
        else:
            values.append(sum(p["ms"] for p in f["passes"] if p["name"] in passes))
    return statistics.median(values)
ts = {"cull", "irradiance", "blur"}
r = load("front")
print(f"GL_RENDERER: {r['gl_renderer']} ({r['platform']}, {r['timing_method']})")
front, nocull = median_of("front", ts), median_of("front_nocull", ts)
print(f"front view texture-space ms: culled {front:.1f}, --no-cull {nocull:.1f}, ratio {front / nocull:.3f} (goal <= 0.37)")
print(f"  texel fraction kept: {r['frames'][-1]['texel_fraction']:.3f}")
for name in ("front", "front_nocull"):
    per_pass = {p: round(median_of(name, {p}), 1) for p in ("cull", "irradiance", "blur")}
    print(f"  {name}: {per_pass}")
far, plain = median_of("far"), median_of("far_plain")
fr = load("far")["frames"][-1]
print(f"far view frame ms (wall, to glFinish): texture-space {far:.1f} (lod {fr['lod']}, reused {fr['lightmap_reused']}), plain {plain:.1f}, ratio {far / plain:.3f} (goal <= 1.1)")
everything = {"shadow", "hair_shadow", "cull", "irradiance", "blur", "final"}
far_gpu, plain_gpu = median_of("far", everything), median_of("far_plain", everything)
print(f"far view GPU time of all passes: texture-space {far_gpu:.1f}, plain {plain_gpu:.1f}, ratio {far_gpu / plain_gpu:.3f}")
away = median_of("away", ts)
print(f"head off-screen texture-space ms: {away:.2f} (passes: {[p['name'] for p in load('away')['frames'][-1]['passes']]})")
PY
rm -rf "$out"
