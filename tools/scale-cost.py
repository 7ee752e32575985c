#!/usr/bin/env python3
"""Measures what a scene costs as its primitive count grows (docs/pruning.md, "Scale"): the size of
the generated GLSL (the scene as inline code, which the ground truth compiles) and of the SPIR-V
of the render pass actually compiled, glslang, pipeline creation, the first dispatches (the warm-up
frames of the pass's two pipeline variants, trace-only and with outputs, which include lavapipe's
LLVM JIT), the pruning build, one timed frame, the time to the first image and the peak memory,
with pruning on and off, for random scenes of spheres and boxes (tools/random-scene.py).

Usage: tools/scale-cost.py [--qtrace build/tools/qtrace] [--size 320x240] [--method sphere]
                           [--prune on,off] [--timeout 900] [--repeat 3] [--field-rays R] N [N ...] > table.md

Each measurement is one `qtrace render ... --stats` process; "first image" is that process's wall
time, from start to exit, and "peak RSS" its maximum resident set. A run that exceeds the timeout
is reported as such rather than left out. Each process gets a new, empty Mesa shader cache
(MESA_SHADER_CACHE_DIR in a temporary folder), so every first dispatch is the cold JIT a first run
pays. The cache is emptied rather than disabled, as on a user's first run: with
MESA_SHADER_CACHE_DISABLE=true, lavapipe (Mesa 22.3) was measured to spend about 0.1 s more on
every dispatch of the quadric field's ray pass (docs/results.md, "Cost against the scene's size").
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))


def run_one(args, scene, prune, out):
    stats = os.path.join(out, "stats.json")
    cmd = [args.qtrace, "render", scene, "--method", args.method, "--size", args.size, "--iterations", "32",
           "--repeat", str(args.repeat), "--prune", prune, "--stats", stats] + args.extra
    start = time.monotonic()
    with tempfile.TemporaryFile(mode="w+") as err, tempfile.TemporaryDirectory() as cache:
        # A cold JIT, as on a first run: an empty shader cache of its own (see the top).
        env = dict(os.environ, MESA_SHADER_CACHE_DIR=cache)
        env.pop("MESA_SHADER_CACHE_DISABLE", None)
        p = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=err, text=True, env=env)
        # Reap the child here with wait4, which reports its own peak resident size (the children's
        # rusage would be the largest of all runs so far).
        while True:
            pid, status, usage = os.wait4(p.pid, os.WNOHANG)
            if pid == p.pid:
                break
            if time.monotonic() - start > args.timeout:
                p.kill()
                os.wait4(p.pid, 0)
                return None, f"over {args.timeout} s"
            time.sleep(0.05)
        p.returncode = os.waitstatus_to_exitcode(status)
        wall = time.monotonic() - start
        rss = usage.ru_maxrss  # KiB on Linux
        err.seek(0)
        stderr = err.read().strip()
    if p.returncode != 0:
        return None, stderr.splitlines()[-1] if stderr else f"exit {p.returncode}"
    with open(stats) as f:
        s = json.load(f)
    s["_wall_s"] = wall
    s["_rss_mib"] = rss / 1024.0
    return s, None


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("counts", type=int, nargs="+")
    ap.add_argument("--qtrace", default=os.path.join(HERE, "..", "build", "tools", "qtrace"))
    ap.add_argument("--size", default="320x240")
    ap.add_argument("--method", default="sphere")
    ap.add_argument("--prune", default="on,off")
    ap.add_argument("--timeout", type=int, default=900)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--field-rays", type=int, help="quadric methods: rays per field grid point")
    args = ap.parse_args()
    args.extra = ["--field-rays", str(args.field_rays)] if args.field_rays else []

    print(f"`qtrace render --method {args.method} --size {args.size} --iterations 32 --repeat {args.repeat}`, "
          "random spheres and boxes (tools/random-scene.py N 1)\n")
    print("| primitives | prune | eval | scene GLSL KiB | SPIR-V KiB | glslang ms | pipeline ms | first dispatches ms | prune build ms "
          "| tape MiB | prims/eval | field build ms | frame ms | first image s | peak RSS MiB |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    with tempfile.TemporaryDirectory() as out:
        for n in args.counts:
            scene = os.path.join(out, f"random{n}.json")
            with open(scene, "w") as f:
                subprocess.run([sys.executable, os.path.join(HERE, "random-scene.py"), str(n), "1"], stdout=f,
                               check=True)
            for prune in args.prune.split(","):
                s, err = run_one(args, scene, prune, out)
                if err:
                    print(f"| {n} | {prune} | - | - | - | - | - | - | - | - | - | - | - | - | {err} |", flush=True)
                    continue
                c, p, g = s["compile_ms"], s.get("prune", {}), s["gpu_ms"]
                pruned = p.get("eval") == "pruned"
                build = f"{p['build_ms'] + p['tape_ms']:.0f}" if pruned else "-"
                tape = f"{p['bytes'] / 2**20:.1f}" if pruned else "-"
                field = f"{s['field']['build_gpu_ms']:.0f}" if "field" in s else "-"
                active = p.get("mean_active_primitives", s["scene"]["primitives"])
                print(f"| {n} | {prune} | {p.get('eval', '-')} | {c['scene_glsl_bytes'] / 1024:.0f} | {c['spirv_words'] * 4 / 1024:.0f} | "
                      f"{c['glslang']:.0f} | {c['pipeline']:.0f} | {g['warmup'] + g['trace_warmup']:.0f} | {build} | {tape} | "
                      f"{active:.1f} | {field} | {g['median']:.1f} | {s['_wall_s']:.1f} | {s['_rss_mib']:.0f} |", flush=True)


if __name__ == "__main__":
    main()
