#!/usr/bin/env python3
"""The pruned-against-unpruned table of docs/results.md from runs of `qtrace bench --prune on,off`.

    tools/bench-table.py RUN_DIR [RUN_DIR ...]      (each holds the results.csv of one --report)

For every scene and method: the median over the runs of each row's median frame (GPU ms),
unpruned -> pruned and their ratio; the primitives per evaluation of the pruned rows; the pruning
build (host) and the quadric field's build, unpruned -> pruned. Then each run's speed-ups, so that
the spread between runs shows. Rows of one iteration limit and one start mode are expected (the
command of tools/paper-bench.sh); others are refused.
"""
import csv
import statistics
import sys
from pathlib import Path

METHODS = ["sphere", "relaxed", "enhanced", "quadric", "quadric-field"]


def fail(message):
    print(f"bench-table.py: {message}", file=sys.stderr)
    sys.exit(2)


def ms(v):
    """Milliseconds with three significant digits below 10 (GPU frames are often below 1 ms)."""
    return f"{v:.1f}" if v >= 10 else f"{v:.3g}"


def load(run_dir):
    path = Path(run_dir) / "results.csv"
    try:
        with open(path, newline="") as f:
            rows = list(csv.DictReader(f))
    except OSError as e:
        fail(f"{path}: {e.strerror}")
    if not rows:
        fail(f"{path}: no rows")
    return rows


def main(argv):
    if len(argv) < 2:
        fail("usage: " + __doc__.strip().splitlines()[2].strip())
    runs = [load(d) for d in argv[1:]]
    cells, scenes, info = {}, [], {}
    for k, rows in enumerate(runs):
        for row in rows:
            for key in ("iterations", "start", "width", "height"):
                info.setdefault(key, row[key])
                if row[key] != info[key]:
                    fail(f"{argv[k + 1]}: rows of more than one {key} ({info[key]}, {row[key]})")
            info.setdefault("device", row["device"])
            info.setdefault("driver", row["driver"])
            info.setdefault("host_cpu", row.get("host_cpu", ""))
            if row["scene"] not in scenes:
                scenes.append(row["scene"])
            cells.setdefault((row["scene"], row["method"], row["prune"]), {})[k] = row

    def rows_of(scene, method, prune):
        return cells.get((scene, method, prune), {})

    def median(scene, method, prune, column):
        values = [float(r[column]) for r in rows_of(scene, method, prune).values()]
        return statistics.median(values) if values else None

    methods = [m for m in METHODS if any((s, m, "on") in cells for s in scenes)]
    print(f"{info['device']} ({info['driver']}), host {info['host_cpu']}; {info['width']} x {info['height']}, "
          f"{info['iterations']} iterations, start {info['start']}; {len(runs)} runs, medians of the runs' medians.\n")
    print("| scene | prims | prims/eval (on) | prune build ms | "
          + " | ".join(f"{m} ms off → on" for m in methods) + " | field build ms off → on |")
    print("|---" * (5 + len(methods)) + "|")
    for s in scenes:
        on = next(iter(rows_of(s, methods[0], "on").values()), None)
        if on is None:
            continue
        line = [Path(s).stem, on["primitives"], f"{float(on['mean_active_primitives']):.2f} ({on['eval']})",
                f"{median(s, methods[0], 'on', 'prune_build_ms'):.0f}"]
        for m in methods:
            a, b = median(s, m, "off", "gpu_ms_median"), median(s, m, "on", "gpu_ms_median")
            line.append("–" if a is None or b is None else f"{ms(a)} → {ms(b)} ({a / b:.2f}×)")
        fa, fb = median(s, "quadric", "off", "field_build_ms"), median(s, "quadric", "on", "field_build_ms")
        line.append("–" if not fa or not fb else f"{fa:.0f} → {fb:.0f} ({fa / fb:.2f}×)")
        print("| " + " | ".join(line) + " |")

    print("\nSpeed-ups of each run (unpruned ÷ pruned frame), the pruning build and the unpruned sphere-tracing frame:\n")
    print("| scene | sphere | quadric | field build | prune build ms | unpruned sphere ms |")
    print("|---|---|---|---|---|---|")
    for s in scenes:
        def ratios(method, column):
            off, on = rows_of(s, method, "off"), rows_of(s, method, "on")
            return ", ".join(f"{float(off[k][column]) / float(on[k][column]):.2f}"
                             for k in sorted(off) if k in on and float(on[k][column]) > 0) or "–"
        build = ", ".join(f"{float(r['prune_build_ms']):.0f}" for r in rows_of(s, "sphere", "on").values()) or "–"
        frame = ", ".join(ms(float(r["gpu_ms_median"])) for r in rows_of(s, "sphere", "off").values()) or "–"
        print(f"| {Path(s).stem} | {ratios('sphere', 'gpu_ms_median')} | {ratios('quadric', 'gpu_ms_median')} | "
              f"{ratios('quadric', 'field_build_ms')} | {build} | {frame} |")


if __name__ == "__main__":
    main(sys.argv)
