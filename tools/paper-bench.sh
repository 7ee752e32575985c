#!/usr/bin/env bash
# The measurement behind the pruning table of docs/results.md, on any machine, into one folder:
#
#   tools/paper-bench.sh [--runs N] [--size WxH] [--repeat N] [--models "0 5 8"] [--prune-mode M] DIR
#
# Each run is one `qtrace bench` of the paper scenes (scenes/paper/model*.json) at 32 iterations,
# every method, pruned and unpruned in the same run, into DIR/runK/ (results.csv, results.json,
# report.md). DIR/devices.txt lists the Vulkan devices, DIR/summary.md has the table of
# docs/results.md: for each scene and method the median over the runs of each row's median frame,
# unpruned -> pruned, the pruning build and the field build (tools/bench-table.py).
# Defaults: 3 runs, 640x480, 15 timed frames per row, the nine scenes, --prune-mode tape ('guards'
# measures the guarded inline code instead, for devices that skip the code a branch leaves out).
# QTRACE names the qtrace to run; by default the launcher of a bundle (tools/bundle.sh) that holds
# this script, else build/tools/qtrace.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(dirname "$here")
runs=3 size=640x480 repeat=15 models="0 1 2 3 4 5 6 7 8" mode=tape dir=
while [ $# -gt 0 ]; do
  case "$1" in
    --runs) runs=$2; shift 2 ;;
    --size) size=$2; shift 2 ;;
    --repeat) repeat=$2; shift 2 ;;
    --models) models=$2; shift 2 ;;
    --prune-mode) mode=$2; shift 2 ;;
    -*) echo "paper-bench.sh: unknown option $1" >&2; exit 2 ;;
    *) [ -z "$dir" ] || { echo "paper-bench.sh: one folder only" >&2; exit 2; }; dir=$1; shift ;;
  esac
done
[ -n "$dir" ] || { echo "usage: tools/paper-bench.sh [--runs N] [--size WxH] [--repeat N] [--models \"0 5 8\"] [--prune-mode M] DIR" >&2; exit 2; }
if [ -z "${QTRACE:-}" ]; then
  if [ -x "$root/qtrace" ]; then QTRACE=$root/qtrace; else QTRACE=$root/build/tools/qtrace; fi
fi
[ -x "$QTRACE" ] || { echo "paper-bench.sh: no qtrace at $QTRACE (build it, or set QTRACE)" >&2; exit 2; }

scenes=()
for m in $models; do
  f=$root/scenes/paper/model$m.json
  [ -f "$f" ] || { echo "paper-bench.sh: no scene $f" >&2; exit 2; }
  scenes+=("$f")
done
mkdir -p "$dir"
"$QTRACE" devices >"$dir/devices.txt"
for r in $(seq 1 "$runs"); do
  echo "paper-bench.sh: run $r of $runs" >&2
  "$QTRACE" bench "${scenes[@]}" --iterations 32 --size "$size" --prune on,off --prune-mode "$mode" --repeat "$repeat" --quiet \
    --report "$dir/run$r" >/dev/null
done
python3 "$here/bench-table.py" "$dir"/run* >"$dir/summary.md"
echo "wrote $dir/summary.md" >&2
