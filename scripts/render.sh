#!/usr/bin/env bash
# Sets up, builds, and renders the default head to skinrender.png (any extra arguments go to
# `skinrender render`).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DSKIN_BUILD_TESTS=OFF >/dev/null
cmake --build build --target skinrender -j"$(nproc)"
./build/skinrender render "$@"
