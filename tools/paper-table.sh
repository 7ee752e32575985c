#!/usr/bin/env bash
# Renders the paper's nine benchmark scenes with every method and prints a markdown table of GPU
# time, SDF evaluations and iterations per ray (the numbers in docs/results.md).
# Usage: tools/paper-table.sh [SIZE] [ITERATIONS] [REPEAT] [FIELD_RAYS]   (defaults 320x240 32 5 4900)
# The quadric methods use the paper's field: 16 grid points along the longest axis, FIELD_RAYS rays each.
set -euo pipefail
cd "$(dirname "$0")/.."
size=${1:-320x240}; iterations=${2:-32}; repeat=${3:-5}; rays=${4:-4900}
out=out/paper; mkdir -p "$out"
for m in 0 1 2 3 4 5 6 7 8; do
  build/tools/qtrace render "scenes/paper/model$m.json" --method all --size "$size" --iterations "$iterations" \
    --repeat "$repeat" --field-res 16 --field-rays "$rays" --stats "$out/model$m.json" >/dev/null
done
/usr/bin/python3 - "$out" <<'PY'
import json, sys, os
out = sys.argv[1]
methods = ["sphere", "relaxed", "enhanced", "reference", "quadric", "quadric-field"]
first = json.load(open(os.path.join(out, "model0-sphere.json")))
print(f"{first['device']['name']} / {first['device']['driver']}, {first['image']['width']}x{first['image']['height']}, "
      f"{first['iteration_limit']} iterations (reference: max(limit, 1000)), median of {first['gpu_ms']['repeat']} timed frames")
print()
print("GPU ms: median; ratio vs sphere in brackets. Evaluations and iterations per ray are means over the rays")
print("that enter the scene's bounding box (in-bounds rays in the second column).")
print()
print("| model | prims | in-bounds rays | sphere ms | relaxed ms | enhanced ms | quadric ms | quadric-field ms | field build ms | reference ms | evals/ray s / r / e / q | iterations/ray s / r / e / q / qf | unconverged s / r / e / q |")
print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
for m in range(9):
    d = {k: json.load(open(os.path.join(out, f"model{m}-{k}.json"))) for k in methods}
    ms = {k: d[k]["gpu_ms"]["median"] for k in methods}
    rel = lambda k: f"{ms[k]:.2f} ({ms[k]/ms['sphere']:.2f}x)"
    four = ["sphere", "relaxed", "enhanced", "quadric"]
    ev = " / ".join(f"{d[k]['rays']['mean_sdf_evaluations_in_bounds']:.2f}" for k in four)
    it = " / ".join(f"{d[k]['rays']['mean_iterations_in_bounds']:.2f}" for k in four + ["quadric-field"])
    un = " / ".join(str(d[k]['rays']['unconverged']) for k in four)
    print(f"| {m} | {d['sphere']['scene']['primitives']} | {d['sphere']['rays']['in_bounds']} | {ms['sphere']:.2f} | "
          f"{rel('relaxed')} | {rel('enhanced')} | {rel('quadric')} | {rel('quadric-field')} | "
          f"{d['quadric']['field']['build_gpu_ms']:.0f} | {ms['reference']:.1f} | {ev} | {it} | {un} |")
PY
