#!/usr/bin/env bash
# Renders the paper's nine benchmark scenes with every method and prints a markdown table of GPU
# time, SDF evaluations and iterations per ray (the numbers in docs/results.md).
# Usage: tools/paper-table.sh [SIZE] [ITERATIONS] [REPEAT]   (defaults 320x240 32 5)
set -euo pipefail
cd "$(dirname "$0")/.."
size=${1:-320x240}; iterations=${2:-32}; repeat=${3:-5}
out=out/paper; mkdir -p "$out"
for m in 0 1 2 3 4 5 6 7 8; do
  build/tools/qtrace render "scenes/paper/model$m.json" --method all --size "$size" --iterations "$iterations" \
    --repeat "$repeat" --stats "$out/model$m.json" >/dev/null
done
/usr/bin/python3 - "$out" <<'PY'
import json, sys, os
out = sys.argv[1]
methods = ["sphere", "relaxed", "enhanced", "reference"]
first = json.load(open(os.path.join(out, "model0-sphere.json")))
print(f"{first['device']['name']} / {first['device']['driver']}, {first['image']['width']}x{first['image']['height']}, "
      f"{first['iteration_limit']} iterations (reference: max(limit, 1000)), median of {first['gpu_ms']['repeat']} timed frames")
print()
print("GPU ms: median; ratio vs sphere in brackets. Evaluations and iterations per ray are means over the rays")
print("that enter the scene's bounding box (in-bounds rays in the second column).")
print()
print("| model | prims | in-bounds rays | sphere ms | relaxed ms | enhanced ms | reference ms | evals/ray s / r / e | iterations/ray s / r / e | unconverged s / r / e |")
print("|---|---|---|---|---|---|---|---|---|---|")
for m in range(9):
    d = {k: json.load(open(os.path.join(out, f"model{m}-{k}.json"))) for k in methods}
    ms = [d[k]["gpu_ms"]["median"] for k in methods]
    ev = " / ".join(f"{d[k]['rays']['mean_sdf_evaluations_in_bounds']:.2f}" for k in methods[:3])
    it = " / ".join(f"{d[k]['rays']['mean_iterations_in_bounds']:.2f}" for k in methods[:3])
    un = " / ".join(str(d[k]['rays']['unconverged']) for k in methods[:3])
    print(f"| {m} | {d['sphere']['scene']['primitives']} | {d['sphere']['rays']['in_bounds']} | {ms[0]:.2f} | {ms[1]:.2f} ({ms[1]/ms[0]:.2f}x) | "
          f"{ms[2]:.2f} ({ms[2]/ms[0]:.2f}x) | {ms[3]:.1f} | {ev} | {it} | {un} |")
PY
