#!/usr/bin/env bash
# The demo: install, build, render scenes/demo.json with every method (render/methods.def), print
# the timing table.
# Outputs (colour, heatmap, depth, stats per method) go to out/.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/build.sh
mkdir -p out
build/tools/qtrace render scenes/demo.json --method all --size 640x480 --iterations 64 --repeat 5 \
  -o out/demo.png --heatmap out/demo-heat.png --depth out/demo-depth.exr --stats out/demo.json "$@"
echo "outputs in out/ (demo-<method>.png, demo-heat-<method>.png, demo-depth-<method>.exr, demo-<method>.json)"
