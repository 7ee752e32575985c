#!/usr/bin/env bash
# Renders the demo: install, build, run. Outputs go to out/.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/build.sh
mkdir -p out
build/tools/qtrace smoke -o out/smoke.png --exr out/smoke.exr --size 512x512
