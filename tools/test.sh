#!/usr/bin/env bash
# The whole test suite: install, build, run every test on lavapipe with validation on.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/build.sh
ctest --test-dir build --output-on-failure -j"$(nproc)" "$@"
