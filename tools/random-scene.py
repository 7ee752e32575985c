#!/usr/bin/env python3
"""Writes a qtrace scene (JSON, docs/scene-format.md) of N random spheres and boxes in a cube, for
measuring how the renderer scales with the primitive count (docs/pruning.md, "Scale").

Usage: tools/random-scene.py N [SEED] > scene.json

The primitives are a flat union of translated spheres and boxes, alternating, with centres uniform
in a cube of edge 10 * cbrt(N / 1000) (so the density stays the same as N grows) and sizes
uniform in [0.15, 0.35]. The same N and SEED always give the same file.
"""
import random
import sys


def main():
    if len(sys.argv) < 2 or not sys.argv[1].isdigit() or int(sys.argv[1]) < 1:
        sys.exit("usage: random-scene.py N [SEED]  (N >= 1 primitives)")
    n = int(sys.argv[1])
    seed = int(sys.argv[2]) if len(sys.argv) > 2 else 1
    rng = random.Random(seed)
    edge = 10.0 * (n / 1000.0) ** (1.0 / 3.0)
    children = []
    for i in range(n):
        c = [round(rng.uniform(-edge / 2, edge / 2), 6) for _ in range(3)]
        s = round(rng.uniform(0.15, 0.35), 6)
        if i % 2 == 0:
            prim = '{"type":"sphere","r":%r}' % s
        else:
            prim = '{"type":"box","size":[%r,%r,%r]}' % (2 * s, 1.5 * s, s)
        children.append('  {"type":"translate","v":[%r,%r,%r],"children":[%s]}' % (c[0], c[1], c[2], prim))
    d = 1.6 * edge
    sys.stdout.write('{"qtrace_scene": 1, "name": "random%d",\n' % n)
    sys.stdout.write(' "description": "%d random spheres and boxes (tools/random-scene.py %d %d)",\n' % (n, n, seed))
    sys.stdout.write(' "camera": {"eye": [%r, %r, %r], "target": [0, 0, 0], "up": [0, 1, 0], "fov_y": 50},\n' % (d, 0.8 * d, d))
    sys.stdout.write(' "root": {"type": "union", "children": [\n%s\n]}}\n' % ",\n".join(children))


if __name__ == "__main__":
    main()
