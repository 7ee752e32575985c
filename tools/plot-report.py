#!/usr/bin/env python3
"""Plots and a markdown report for a `qtrace bench --report DIR` folder.

Usage: plot-report.py DIR

Reads DIR/results.json (the bench's rows) and writes into DIR, per scene (the scene file's stem):
  SCENE-pareto.svg       error against GPU time, one curve per method across the iteration limits
  SCENE-unconverged.svg  unconverged rays (%) against the iteration limit (the paper's Fig. 8b)
  SCENE-evaluations.svg  SDF evaluations per ray against the iteration limit (Fig. 8a)
and over all scenes summary.svg (GPU time relative to enhanced tracing, and the surface error, at
one iteration limit), a PNG beside every SVG, and report.md, which embeds them.

Every row is one (scene, method, iteration limit, prune, start, shader files) measurement; each
combination of method, prune, start and shader files ("glsl": the built-in ones, or those of
qtrace bench --glsl-variant) is one curve. The output depends only on results.json: a fixed style, no
dates in the files and a fixed SVG hash salt, so that the same rows give the same bytes.
Exit status: 0 on success, 2 when results.json is missing or malformed, 3 without matplotlib.
"""
import json
import math
import os
import sys

# One colour per method in every plot, by the method's position in qtrace's method table (the rows'
# "method_index"), so that a method keeps its colour whichever methods a file has: matplotlib's
# default cycle, with grey at the fourth place (the reference) and the cycle's red moved after it.
PALETTE = ["#1f77b4", "#ff7f0e", "#2ca02c", "#7f7f7f", "#d62728", "#9467bd", "#8c564b", "#e377c2",
           "#bcbd22", "#17becf"]
LINESTYLES = ["-", "--", ":", "-."]
MARKERS = ["o", "s", "^", "D"]
HATCHES = [None, "//", "..", "xx"]  # the bars' counterpart of the line styles


class ReportError(Exception):
    """results.json is missing or malformed; the message says what and where."""


def fail(message, code=2):
    print(f"plot-report: {message}", file=sys.stderr)
    sys.exit(code)


# ---- Reading -----------------------------------------------------------------------------------

def number(value):
    """A finite float, or None for absent, null, non-numeric or non-finite values."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return None
    value = float(value)
    return value if math.isfinite(value) else None


def get(row, *keys):
    """row[k0][k1]..., or None where a level is missing or not an object."""
    for k in keys:
        if not isinstance(row, dict) or k not in row:
            return None
        row = row[k]
    return row


def load_rows(folder):
    path = os.path.join(folder, "results.json")
    if not os.path.isfile(path):
        raise ReportError(f"{path}: missing (run `qtrace bench ... --report {folder}` first)")
    try:
        with open(path, encoding="utf-8") as f:
            rows = json.load(f)
    except json.JSONDecodeError as e:
        raise ReportError(f"{path}:{e.lineno}:{e.colno}: not valid JSON: {e.msg}") from None
    except (OSError, UnicodeDecodeError) as e:
        raise ReportError(f"{path}: cannot read: {e}") from None
    if not isinstance(rows, list):
        raise ReportError(f"{path}: expected a JSON array of rows, got {type(rows).__name__}")
    if not rows:
        raise ReportError(f"{path}: holds no rows")
    for i, row in enumerate(rows):
        where = f"{path}: row {i}"
        if not isinstance(row, dict):
            raise ReportError(f"{where}: expected an object, got {type(row).__name__}")
        for key in ("scene", "method"):
            if not isinstance(row.get(key), str) or not row[key]:
                raise ReportError(f"{where}: '{key}' must be a non-empty string")
        if not isinstance(row.get("iterations"), int) or isinstance(row.get("iterations"), bool) or row["iterations"] < 1:
            raise ReportError(f"{where}: 'iterations' must be a positive integer")
        if number(get(row, "gpu_ms", "median")) is None:
            raise ReportError(f"{where}: 'gpu_ms.median' must be a finite number")
    return rows


# ---- Grouping ----------------------------------------------------------------------------------

def prune_of(row):
    requested = get(row, "prune", "requested")
    return None if requested is None else ("on" if requested else "off")


def start_of(row):
    start = row.get("start")
    return start if isinstance(start, str) else None


def glsl_of(row):
    """The shader files of the row: "default", or "variant" (qtrace bench --glsl-variant)."""
    glsl = row.get("glsl")
    return glsl if isinstance(glsl, str) else "default"


def method_indices(rows):
    """method -> its position in qtrace's method table (the rows' "method_index"); methods of rows
    without one come after, in the order of their names."""
    index = {}
    for r in rows:
        i = r.get("method_index")
        if isinstance(i, int) and not isinstance(i, bool) and i >= 0:
            index.setdefault(r["method"], i)
    rest = sorted({r["method"] for r in rows} - set(index))
    top = max(index.values(), default=-1)
    for k, m in enumerate(rest):
        index[m] = top + 1 + k
    return index


class Curves:
    """The (method, prune, start, glsl) combinations of a file, their labels and their styles."""

    def __init__(self, rows):
        keys = {Curves.key(r) for r in rows}
        index = method_indices(rows)
        self.keys = sorted(keys, key=lambda k: (index[k[0]], str(k[1]), str(k[2]), k[3]))
        # Suffixes only where the file varies them: a plain bench has labels like "quadric".
        self.vary_prune = len({k[1] for k in keys}) > 1
        self.vary_start = len({k[2] for k in keys}) > 1
        self.vary_glsl = len({k[3] for k in keys}) > 1
        variants = sorted({(k[1], k[2], k[3]) for k in keys}, key=lambda v: (str(v[0]), str(v[1]), v[2]))
        self.variant_index = {v: i for i, v in enumerate(variants)}
        self.colors = {m: PALETTE[i % len(PALETTE)] for m, i in index.items()}

    @staticmethod
    def key(row):
        return (row["method"], prune_of(row), start_of(row), glsl_of(row))

    def label(self, key):
        method, prune, start, glsl = key
        parts = []
        if self.vary_prune:
            parts.append(f"prune {prune if prune else '?'}")
        if self.vary_start:
            parts.append(start if start else "start ?")
        if self.vary_glsl:
            parts.append(glsl)
        return f"{method} ({', '.join(parts)})" if parts else method

    def variant(self, key):
        return self.variant_index[(key[1], key[2], key[3])]

    def style(self, key):
        v = self.variant(key)
        return {"color": self.colors[key[0]], "linestyle": LINESTYLES[v % len(LINESTYLES)],
                "marker": MARKERS[v % len(MARKERS)]}


def scene_names(rows):
    """scene path -> the name its files get: the file stem, made unique if two scenes share one."""
    paths = sorted({r["scene"] for r in rows})
    stems = {}
    for p in paths:
        stems.setdefault(os.path.splitext(os.path.basename(p))[0] or "scene", []).append(p)
    names = {}
    for stem, ps in stems.items():
        if len(ps) == 1:
            names[ps[0]] = stem
        else:
            for i, p in enumerate(ps):
                names[p] = f"{stem}-{i + 1}"
    return names


# ---- Derived quantities ------------------------------------------------------------------------

def surface_error(row):
    return number(get(row, "vs_reference", "surface_error_px", "median"))


def depth_error(row):
    return number(get(row, "vs_reference", "mean_depth_error_rel_size"))


def table1_ratio(row):
    v = number(get(row, "vs_reference", "depth_error_sum_vs_sphere"))
    return v if v is not None and v >= 0 else None  # the bench writes -1 where sphere has no error sum


def in_bounds_rays(row):
    """The rays that entered the box: the sums over all rays and over the rays in the box are equal
    (a ray that misses the box takes no step and no evaluation), so the ratio of the two means is the
    share in the box. None where neither mean is positive."""
    total = rays_total(row)
    if total is None:
        return None
    for over_all, over_box in (("mean_sdf_evaluations", "mean_sdf_evaluations_in_bounds"),
                               ("mean_iterations", "mean_iterations_in_bounds")):
        a, b = number(row.get(over_all)), number(row.get(over_box))
        if a is not None and b is not None and a > 0 and b > 0:
            return round(total * a / b)
    return None


def rays_total(row):
    w, h = number(row.get("width")), number(row.get("height"))
    return w * h if w and h else None


def wide(values):
    values = [v for v in values if v is not None and v > 0]
    return len(values) > 1 and max(values) / min(values) > 10


def fmt(value, spec):
    return "-" if value is None else format(value, spec)


# ---- Plots -------------------------------------------------------------------------------------

def save(fig, folder, stem):
    for ext in ("svg", "png"):
        # No date in the SVG; the PNG's only metadata is the matplotlib version.
        metadata = {"Date": None} if ext == "svg" else {}
        fig.savefig(os.path.join(folder, f"{stem}.{ext}"), format=ext, metadata=metadata)
    import matplotlib.pyplot as plt
    plt.close(fig)


def by_curve(rows, curves):
    out = {}
    for r in rows:
        out.setdefault(Curves.key(r), []).append(r)
    return [(k, sorted(out[k], key=lambda r: r["iterations"])) for k in curves.keys if k in out]


def figure_legend(fig, axes):
    """One legend below the panels, from the first panel that has labelled curves, four to a row;
    returns its number of rows."""
    for ax in axes:
        handles, labels = ax.get_legend_handles_labels()
        if handles:
            fig.legend(handles, labels, loc="lower center", ncol=min(len(labels), 4), fontsize=8, frameon=False)
            return math.ceil(len(labels) / 4)
    return 0


def plot_pareto(plt, folder, name, rows, curves):
    use_surface = all(surface_error(r) is not None for r in rows if not r.get("ground_truth", False))
    err = surface_error if use_surface else depth_error
    err_label = "median surface error (pixels)" if use_surface else "mean depth error / scene size"
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.5))
    panels = [(axes[0], err, err_label, True), (axes[1], table1_ratio, "depth error sum vs sphere (Table 1)", None)]
    times = [number(get(r, "gpu_ms", "median")) for r in rows]
    for ax, value, label, log in panels:
        plotted = []
        for key, rs in by_curve(rows, curves):
            pts = [(number(get(r, "gpu_ms", "median")), value(r), r["iterations"]) for r in rs]
            pts = [p for p in pts if p[0] is not None and p[1] is not None and (not log or p[1] > 0)]
            if not pts:
                continue
            ax.plot([p[0] for p in pts], [p[1] for p in pts], label=curves.label(key), **curves.style(key))
            for x, y, it in pts:
                ax.annotate(str(it), (x, y), textcoords="offset points", xytext=(4, 4), fontsize=7)
            plotted += [p[1] for p in pts]
        if log or (log is None and wide(plotted)):
            ax.set_yscale("log")
        if wide(times):
            ax.set_xscale("log")
        ax.set_xlabel("GPU time (ms, median)")
        ax.set_ylabel(label)
        ax.grid(True, which="both", alpha=0.3)
        if not plotted:
            ax.text(0.5, 0.5, "no data", transform=ax.transAxes, ha="center", va="center")
    legend_rows = figure_legend(fig, axes)
    fig.suptitle(f"{name}: error against GPU time (points: iteration limit)", fontsize=11)
    fig.tight_layout(rect=(0, 0.01 + 0.05 * legend_rows, 1, 0.97))
    save(fig, folder, f"{name}-pareto")


def iteration_axis(ax, rows):
    limits = sorted({r["iterations"] for r in rows})
    if len(limits) > 1 and limits[-1] / limits[0] >= 4:
        ax.set_xscale("log", base=2)
    ax.set_xticks(limits)
    ax.set_xticklabels([str(v) for v in limits])
    ax.minorticks_off()
    ax.set_xlabel("iteration limit")


def plot_series(plt, folder, name, stem, rows, curves, value, ylabel, title):
    fig, ax = plt.subplots(figsize=(7, 4.5))
    any_point = False
    for key, rs in by_curve(rows, curves):
        pts = [(r["iterations"], value(r)) for r in rs]
        pts = [p for p in pts if p[1] is not None]
        if pts:
            ax.plot([p[0] for p in pts], [p[1] for p in pts], label=curves.label(key), **curves.style(key))
            any_point = True
    iteration_axis(ax, rows)
    ax.set_ylabel(ylabel)
    ax.set_title(f"{name}: {title}", fontsize=11)
    ax.grid(True, alpha=0.3)
    if any_point:
        ax.legend(fontsize=8)
    else:
        ax.text(0.5, 0.5, "no data", transform=ax.transAxes, ha="center", va="center")
    fig.tight_layout()
    save(fig, folder, f"{name}-{stem}")


def unconverged_share(rows):
    """(value function, axis label): over the rays in the box when every row lets us derive them."""
    over_box = all(in_bounds_rays(r) for r in rows)

    def share(row):
        n = number(row.get("unconverged"))
        total = in_bounds_rays(row) if over_box else rays_total(row)
        return None if n is None or not total else 100.0 * n / total

    label = "unconverged rays (% of the rays that enter the box)" if over_box else "unconverged rays (% of all pixels)"
    return share, label


def chosen_limit(rows):
    limits = {r["iterations"] for r in rows}
    return 32 if 32 in limits else max(limits)


def plot_summary(plt, folder, rows, curves, names):
    limit = chosen_limit(rows)
    at = [r for r in rows if r["iterations"] == limit]
    scenes = sorted({r["scene"] for r in at}, key=lambda s: names[s])
    methods = {r["method"] for r in at}
    base_method = "enhanced" if "enhanced" in methods else "sphere" if "sphere" in methods else None

    def baseline(row):
        for r in at:
            if (r["scene"] == row["scene"] and r["method"] == base_method and prune_of(r) == prune_of(row)
                    and start_of(r) == start_of(row)):
                return number(get(r, "gpu_ms", "median"))
        return None

    def relative_time(row):
        t, b = number(get(row, "gpu_ms", "median")), baseline(row)
        return t / b if t is not None and b else None

    use_surface = all(surface_error(r) is not None for r in at if not r.get("ground_truth", False))
    err = surface_error if use_surface else depth_error
    panels = [
        (relative_time if base_method else (lambda r: number(get(r, "gpu_ms", "median"))),
         f"GPU time relative to {base_method}" if base_method else "GPU time (ms, median)", False),
        (err, "median surface error (pixels)" if use_surface else "mean depth error / scene size", True),
    ]
    keys = [k for k in curves.keys if any(Curves.key(r) == k for r in at)]
    fig, axes = plt.subplots(2, 1, figsize=(max(7, 1.2 * len(scenes) * max(1, len(keys)) / 3 + 3), 8))
    width = 0.8 / max(1, len(keys))
    for ax, (value, label, log) in zip(axes, panels):
        drawn = []
        for i, key in enumerate(keys):
            xs, ys = [], []
            for j, s in enumerate(scenes):
                match = [r for r in at if r["scene"] == s and Curves.key(r) == key]
                v = value(match[0]) if match else None
                if v is not None and (not log or v > 0):
                    xs.append(j - 0.4 + width * (i + 0.5))
                    ys.append(v)
            ax.bar(xs, ys, width=width, color=curves.style(key)["color"], label=curves.label(key),
                   hatch=HATCHES[curves.variant(key) % len(HATCHES)], edgecolor="white", linewidth=0.5)
            drawn += ys
        if log:
            ax.set_yscale("log")
            if drawn:  # bars on a log axis start at its bottom: put it well below the smallest
                ax.set_ylim(bottom=min(drawn) / 3)
        elif base_method:
            ax.axhline(1.0, color="black", linewidth=0.8)
        ax.set_xticks(range(len(scenes)))
        ax.set_xticklabels([names[s] for s in scenes])
        ax.set_ylabel(label)
        ax.grid(True, axis="y", alpha=0.3)
    legend_rows = figure_legend(fig, axes)
    fig.suptitle(f"all scenes at {limit} iterations", fontsize=11)
    fig.tight_layout(rect=(0, 0.005 + 0.03 * legend_rows, 1, 0.98))
    save(fig, folder, "summary")
    return limit, base_method


# ---- report.md ---------------------------------------------------------------------------------

def table_rows(rows, curves):
    return sorted(rows, key=lambda r: (curves.keys.index(Curves.key(r)), r["iterations"]))


def markdown(rows, curves, names, limit, base_method):
    devices = sorted({f"{r.get('device', '?')} / {r.get('driver', '?')}" for r in rows})
    first = rows[0]
    out = ["# qtrace bench report", ""]
    out.append(f"Device: {'; '.join(devices)}.")
    out.append("")
    size = f"{first.get('width', '?')}x{first.get('height', '?')}"
    limits = ", ".join(str(v) for v in sorted({r["iterations"] for r in rows}))
    out.append(f"{len(names)} scenes, {len(curves.keys)} curves, iteration limits {limits}, {size} pixels. "
               "Each SVG has a PNG beside it.")
    out.append("")
    out.append("## All scenes")
    out.append("")
    rel = f"relative to {base_method}" if base_method else "in ms"
    out.append(f"![GPU time {rel} and surface error of every scene at {limit} iterations](summary.svg)")
    out.append("")
    header = ("| method | limit | GPU ms | evals/ray | iterations/ray | unconverged | hits | status != ref "
              "| surface err px (median / p99) | depth err / size | sum vs sphere | false hits band / beyond "
              "| false misses band / beyond |")
    for scene in sorted(names, key=lambda s: names[s]):
        name = names[scene]
        rs = [r for r in rows if r["scene"] == scene]
        prims = rs[0].get("primitives", "?")
        out += [f"## {name}", "", f"`{scene}`, {prims} primitives.", ""]
        out.append(f"![{name}: error against GPU time]({name}-pareto.svg)")
        out.append("")
        out.append(f"![{name}: unconverged rays against iterations]({name}-unconverged.svg)")
        out.append(f"![{name}: SDF evaluations per ray against iterations]({name}-evaluations.svg)")
        out.append("")
        out.append(header)
        out.append("|" + "---|" * (header.count("|") - 1))
        for r in table_rows(rs, curves):
            v = r.get("vs_reference", {}) if isinstance(r.get("vs_reference"), dict) else {}
            sp = get(r, "vs_reference", "surface_error_px")
            surf = "-" if not isinstance(sp, dict) else f"{fmt(number(sp.get('median')), '.3g')} / {fmt(number(sp.get('p99')), '.3g')}"
            fh = (number(v.get("false_hits_in_band")), number(v.get("false_hits_beyond")))
            fm = (number(v.get("false_misses_in_band")), number(v.get("false_misses_beyond")))
            out.append("| " + " | ".join([
                curves.label(Curves.key(r)),
                str(r["iterations"]),
                fmt(number(get(r, "gpu_ms", "median")), ".3f"),
                fmt(number(r.get("mean_sdf_evaluations_in_bounds")), ".2f"),
                fmt(number(r.get("mean_iterations_in_bounds")), ".2f"),
                fmt(number(r.get("unconverged")), ".0f"),
                fmt(number(r.get("hits")), ".0f"),
                fmt(number(v.get("status_differs")), ".0f"),
                surf,
                fmt(depth_error(r), ".3g"),
                fmt(table1_ratio(r), ".4f"),
                f"{fmt(fh[0], '.0f')} / {fmt(fh[1], '.0f')}",
                f"{fmt(fm[0], '.0f')} / {fmt(fm[1], '.0f')}",
            ]) + " |")
        out.append("")
    return "\n".join(out)


# ---- Main --------------------------------------------------------------------------------------

def main(argv):
    if len(argv) != 2 or argv[1] in ("-h", "--help"):
        print(__doc__.strip(), file=sys.stderr if len(argv) != 2 else sys.stdout)
        return 0 if len(argv) == 2 else 2
    folder = argv[1]
    try:
        rows = load_rows(folder)
    except ReportError as e:
        fail(str(e))
    try:
        import matplotlib
    except ImportError:
        fail("matplotlib is not installed (Debian: apt-get install python3-matplotlib)", 3)
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    plt.style.use("default")
    matplotlib.rcParams.update({
        "svg.hashsalt": "qtrace-report",  # stable ids inside the SVGs
        "svg.fonttype": "path",
        "font.family": "DejaVu Sans",
        "font.size": 9,
        "savefig.dpi": 100,
        "figure.dpi": 100,
        "path.simplify": False,
    })
    curves = Curves(rows)
    names = scene_names(rows)
    for scene, name in sorted(names.items(), key=lambda kv: kv[1]):
        rs = [r for r in rows if r["scene"] == scene]
        plot_pareto(plt, folder, name, rs, curves)
        share, label = unconverged_share(rs)
        plot_series(plt, folder, name, "unconverged", rs, curves, share, label, "unconverged rays (Fig. 8b)")
        plot_series(plt, folder, name, "evaluations", rs, curves,
                    lambda r: number(r.get("mean_sdf_evaluations_in_bounds")),
                    "SDF evaluations per ray (rays that enter the box)", "SDF evaluations per ray (Fig. 8a)")
    limit, base_method = plot_summary(plt, folder, rows, curves, names)
    with open(os.path.join(folder, "report.md"), "w", encoding="utf-8") as f:
        f.write(markdown(rows, curves, names, limit, base_method) + "\n")
    print(f"plot-report: wrote {os.path.join(folder, 'report.md')} and {3 * len(names) + 1} plots (SVG and PNG)")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
