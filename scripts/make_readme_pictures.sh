#!/usr/bin/env bash
# Remakes the README's pictures with skin-es's own renderer:
#   skinrender.png                          the built-in head, `skinrender render` as it comes
#   head-three-quarter.png                  the built-in head from a three-quarter view
#   scan-lips-plain-vs-texture-space.png    lips and chin of the Lee Perry-Smith scan, plain
#                                           Lambert beside texture-space diffusion
# Usage: scripts/make_readme_pictures.sh [SKINRENDER (build/skinrender)] [OUT_DIR (docs)]
# The scan (CC BY 3.0, Lee Perry-Smith / Infinite-Realities) is read from ../shared/assets (or
# $SKIN_SHARED_ASSETS); nothing of it is copied here, only what skinrender renders from it.
set -euo pipefail
repo_root="$(cd "$(dirname "$0")/.." && pwd)"
skinrender="${1:-$repo_root/build/skinrender}"
out_dir="${2:-$repo_root/docs}"
assets_dir="${SKIN_SHARED_ASSETS:-$repo_root/../shared/assets}"
scan_dir="$assets_dir/LeePerrySmith"

fail() {
  echo "make_readme_pictures: $*" >&2
  exit 2
}
[ -x "$skinrender" ] ||
  fail "$skinrender: no skinrender binary there (cmake --build build --target skinrender)"
[ -d "$assets_dir" ] ||
  fail "$assets_dir: not found; the scan close-up needs the Lee Perry-Smith scan (see README)"
[ -f "$scan_dir/LeePerrySmith.glb" ] || fail "$scan_dir/LeePerrySmith.glb: not found"
# Debian's python3, where matplotlib and numpy are installed (a pyenv python3 on PATH lacks them).
python="/usr/bin/python3"
[ -x "$python" ] || python="python3"
"$python" -c "import matplotlib, numpy" 2>/dev/null ||
  fail "$python: needs matplotlib and numpy (apt-get install python3-matplotlib python3-numpy)"
mkdir -p "$out_dir"

work_dir="$(mktemp -d)"
trap 'rm -rf "$work_dir"' EXIT

render() {
  "$skinrender" render "$@" 2>"$work_dir/render.log" || {
    cat "$work_dir/render.log" >&2
    fail "skinrender render $*: failed"
  }
  grep "^skinrender: wrote" "$work_dir/render.log" >&2
}

# 1. The built-in head: the default command (board generic-mesa, 800x480), and a three-quarter
# view, turned 35 degrees so the nose's shadow and the ear both show, a little from above.
render --out "$out_dir/skinrender.png"
render --camera-orbit 35 --camera-elevation 5 --out "$out_dir/head-three-quarter.png"

# 2. The scan's lips and chin. No camera target on the command line, so the whole face is
# rendered close and large (the camera aims at the bust's centre, near the chin) and cropped.
# The key comes from above and to the viewer's left: the nose shadows the upper lip and the
# lower lip shadows the chin, the edges where texture-space's blur shows against plain's step.
cat >"$work_dir/LeePerrySmith.skin.json" <<EOF
{"materials": {"Material.002": {
  "base_color": "$scan_dir/Map-COL.jpg",
  "normal": "$scan_dir/Infinite-Level_02_Tangent_SmoothUV.jpg",
  "specular": "$scan_dir/Map-SPEC.jpg",
  "flip_y": true}}}
EOF
key_light_dir="-0.3,1,0.3"  # tried: from the upper right and steeper; this shows the most red
scan_view=(--scene "$scan_dir/LeePerrySmith.glb" --sidecar "$work_dir/LeePerrySmith.skin.json"
  --asset-root "$scan_dir"
  --size 1200x1200 --camera-distance 0.2 --camera-elevation -5 --light-dir "$key_light_dir")
lips_crop="250,130,950,830"  # pixels of the 1200x1200 render: upper lip to the jaw
for technique in plain texture-space; do
  render "${scan_view[@]}" --technique "$technique" --out "$work_dir/scan-$technique.png"
done
"$python" "$repo_root/scripts/compose_pictures.py" side-by-side \
  "$work_dir/scan-plain.png" "$work_dir/scan-texture-space.png" \
  "$out_dir/scan-lips-plain-vs-texture-space.png" --crop "$lips_crop" \
  --left-label "plain (direct Lambert)" --right-label "texture-space (light map + blur)" \
  --caption "Key light from above left (--light-dir $key_light_dir): the lower lip's shadow on \
the chin." \
  --caption "Rendered by skin-es from \"Infinite, 3D Head Scan\" by Lee Perry-Smith \
(Infinite-Realities, ir-ltd.net), CC BY 3.0."
# How far the two differ at plain's shadow edges, so a rerun can tell the picture still shows it.
"$python" "$repo_root/scripts/compose_pictures.py" penumbra \
  "$work_dir/scan-plain.png" "$work_dir/scan-texture-space.png" --crop "$lips_crop" >&2
