#!/usr/bin/env bash
# A long fuzzing session with libFuzzer (Debian's clang), one target after the other:
#
#   tools/fuzz.sh [SECONDS_PER_TARGET]    default 600
#
# Builds build-fuzz/ (clang, -DQTRACE_FUZZ=ON: only the scene readers, the GLSL emitter and the
# fuzz targets, with ASan and UBSan), seeds a corpus per target from the shipped scenes
# (build-fuzz/corpus/json, build-fuzz/corpus/csg; it grows across sessions) and runs each target
# with a 10 s per-input timeout. A crash, a sanitizer report, a broken property (an exception that
# is not an InputError, a bad message) or a hang stops the target and leaves the input as
# build-fuzz/crash-*, timeout-* or leak-*; replay one with
#   build-fuzz/tests/fuzz/fuzz_json_scene build-fuzz/crash-...
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-600}"

tools/install-deps.sh --fuzz
cmake -S . -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ -DQTRACE_FUZZ=ON >/dev/null
cmake --build build-fuzz -j"$(nproc)"

status=0
for target in json csg; do
  corpus="build-fuzz/corpus/$target"
  mkdir -p "$corpus"
  for f in $(find scenes -name "*.$target"); do cp "$f" "$corpus/seed-${f//\//_}"; done  # unique names
  echo "qtrace: fuzzing the $target reader for $seconds s (corpus $corpus)"
  (cd build-fuzz && ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
    "tests/fuzz/fuzz_${target}_scene" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=4096 \
    -max_len=262144 -dict="../tests/fuzz/$target.dict" -print_final_stats=1 "corpus/$target") || status=$?
done
exit "$status"
