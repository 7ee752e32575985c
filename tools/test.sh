#!/usr/bin/env bash
# The whole test suite: install, build, run every test on lavapipe with validation on.
#
#   tools/test.sh [ctest args]              build/ (RelWithDebInfo), every test
#   tools/test.sh --sanitize [ctest args]   build-asan/ with AddressSanitizer + UndefinedBehaviorSanitizer,
#                                           every test; any sanitizer report fails the run
#   tools/test.sh --bundle                  the bundle of tools/bundle.sh (a build without image files,
#                                           into out/bundle-check/): it loads its libraries from its own
#                                           folder, refuses image outputs with exit code 2 and runs
#                                           tools/paper-bench.sh on two small scenes
#
# The sanitizer build (-DQTRACE_SANITIZE=ON, see CMakeLists.txt): leaks are checked at exit with
# tests/sanitizer/lsan.supp, which names only Mesa/lavapipe, LLVM and Vulkan validation-layer
# libraries; tests/sanitizer/keep_vulkan_libraries.cpp, preloaded, keeps those libraries mapped until
# then so that their leaks can be told from ours. Every report is also written to
# build-asan/sanitizer-reports/ (log_path), and the run fails when that folder is not empty
# afterwards, so a report in a qtrace process that a test expected to fail still counts.
set -euo pipefail
cd "$(dirname "$0")/.."

if [ "${1:-}" = "--bundle" ]; then
  b=out/bundle-check
  # bundle.sh itself fails unless every library the binary needs beyond glibc comes from the bundle.
  tools/bundle.sh "$b" >/dev/null
  fail() { echo "qtrace: bundle check: $*" >&2; exit 1; }
  "$b/qtrace" devices >/dev/null || fail "qtrace devices failed"
  rm -f "$b/x.png"
  rc=0
  err=$("$b/qtrace" render scenes/paper/model0.json -o "$b/x.png" 2>&1 >/dev/null) || rc=$?
  [ "$rc" = 2 ] || fail "a PNG output gave exit code $rc, not 2"
  case "$err" in *"without image files"*) ;; *) fail "a PNG output said: $err" ;; esac
  [ ! -e "$b/x.png" ] || fail "a refused PNG output was written"
  "$b/tools/paper-bench.sh" --runs 1 --repeat 1 --models "0 5" --size 64x48 "$b/bench" 2>/dev/null
  grep -q '^| model0 | 5 | 5.00 (inline)' "$b/bench/summary.md" || fail "no inlined model0 row in $b/bench/summary.md"
  grep -q '^| model5 | 69 | [0-9.]* (pruned)' "$b/bench/summary.md" || fail "no pruned model5 row in $b/bench/summary.md"
  echo "qtrace: bundle check passed ($(du -sh "$b" | cut -f1) in $b)"
  exit
fi

if [ "${1:-}" != "--sanitize" ]; then
  tools/build.sh
  ctest --test-dir build --output-on-failure -j"$(nproc)" "$@"
  exit
fi
shift

tools/install-deps.sh
cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DQTRACE_SANITIZE=ON >/dev/null
cmake --build build-asan -j"$(nproc)"

reports="$PWD/build-asan/sanitizer-reports"
rm -rf "$reports"
mkdir -p "$reports"
# halt_on_error: the first report ends the process with a failure; detect_leaks: LeakSanitizer at exit.
# verify_asan_link_order=0: the preloaded helper comes before the ASan runtime, which is harmless
# here (it defines no allocation functions) but would otherwise stop every process.
export ASAN_OPTIONS="halt_on_error=1:detect_leaks=1:print_stacktrace=1:verify_asan_link_order=0:log_path=$reports/asan"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1:log_path=$reports/ubsan"
export LSAN_OPTIONS="suppressions=$PWD/tests/sanitizer/lsan.supp:print_suppressions=0"
export LD_PRELOAD="$PWD/build-asan/tests/sanitizer/libqtrace_keep_vulkan_libraries.so${LD_PRELOAD:+ $LD_PRELOAD}"
status=0
ctest --test-dir build-asan --output-on-failure -j"$(nproc)" "$@" || status=$?
if [ -n "$(ls -A "$reports")" ]; then
  echo "qtrace: sanitizer reports (build-asan/sanitizer-reports):"
  for f in "$reports"/*; do echo "== $f"; head -60 "$f"; done
  status=1
fi
exit "$status"
