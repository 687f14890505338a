#!/usr/bin/env python3
"""The farm's overhead on one machine: a render of the whole against N
sample-range parts run P at a time (each with 1 thread) and `prism merge`,
alternated RUNS times, with the merged EXR compared byte for byte.

    bench/farm_overhead.py scenes/cornell.toml
    bench/farm_overhead.py scenes/dragon.toml --spp 64 --parts 8 --jobs 2 --runs 2

Each part's output says how long its render took; the rest of its wall time
is start-up (scene load and BVH build), which the cost model of docs/farm.md
charges once per part. Prints a Markdown table; --json adds the raw numbers.
"""

import argparse
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
from concurrent.futures import ThreadPoolExecutor

RENDERED = re.compile(r"rendered \d+x\d+, \d+ spp in ([0-9.]+) (ms|s)")


def run(cmd):
    t = time.perf_counter()
    p = subprocess.run(cmd, capture_output=True, text=True)
    wall = time.perf_counter() - t
    if p.returncode != 0:
        sys.exit(f"failed: {' '.join(cmd)}\n{p.stderr}")
    m = RENDERED.search(p.stderr)
    render = float(m.group(1)) / (1000.0 if m.group(2) == "ms" else 1.0) if m else float("nan")
    return wall, render


def spp_of(prism, scene, flags):
    out = subprocess.run([prism, "check", scene, "--stats", *flags], capture_output=True, text=True, check=True)
    m = re.search(r"(\d+)x(\d+), (\d+) spp", out.stdout + out.stderr)
    if not m:
        sys.exit(f"cannot read the size and spp of {scene} from `prism check --stats`")
    return int(m.group(3)), (int(m.group(1)), int(m.group(2)))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("scene")
    ap.add_argument("--prism", default="target/release/prism")
    ap.add_argument("--parts", type=int, default=8)
    ap.add_argument("--jobs", type=int, default=2, help="parts run at once (each with 1 thread)")
    ap.add_argument("--runs", type=int, default=2, help="alternated whole/farm pairs")
    ap.add_argument("--spp", type=int, help="replace the scene's spp")
    ap.add_argument("--width", type=int)
    ap.add_argument("--height", type=int)
    ap.add_argument("--by", choices=["samples", "tiles"], default="samples", help="sample ranges or bands of rows")
    ap.add_argument("--json", action="store_true")
    a = ap.parse_args()
    flags = []
    for k in ("spp", "width", "height"):
        if getattr(a, k) is not None:
            flags += [f"--{k}", str(getattr(a, k))]
    spp, (width, height) = spp_of(a.prism, a.scene, flags)
    if a.by == "samples" and a.parts > spp:
        sys.exit(f"{a.parts} parts of {spp} spp: give --spp of at least {a.parts}")
    split = lambda n: [(i * n // a.parts, (i + 1) * n // a.parts) for i in range(a.parts)]
    if a.by == "samples":
        part_flags = [["--samples", f"{s}..{e}"] for s, e in split(spp)]
    else:
        part_flags = [["--crop", f"0,{y0},{width},{y1}"] for y0, y1 in split(height)]
    tmp = tempfile.mkdtemp(prefix="prism-farm-bench-")
    rows = []
    try:
        for r in range(a.runs):
            whole = os.path.join(tmp, "whole.exr")
            w_wall, w_render = run([a.prism, "render", a.scene, "-o", whole, *flags])
            t0 = time.perf_counter()
            parts = [os.path.join(tmp, f"part{i}.exr") for i in range(a.parts)]
            cmds = [
                [a.prism, "render", a.scene, "-o", p, "-t", "1", *pf, *flags]
                for p, pf in zip(parts, part_flags)
            ]
            with ThreadPoolExecutor(a.jobs) as pool:
                part_times = list(pool.map(run, cmds))
            t_parts = time.perf_counter() - t0
            merged = os.path.join(tmp, "merged.exr")
            m_wall, _ = run([a.prism, "merge", *parts, "-o", merged, "-q"])
            f_wall = time.perf_counter() - t0
            with open(whole, "rb") as x, open(merged, "rb") as y:
                same = x.read() == y.read()
            startup = [pw - pr for pw, pr in part_times]
            rows.append(
                {
                    "run": r,
                    "whole_wall": w_wall,
                    "whole_render": w_render,
                    "farm_wall": f_wall,
                    "parts_wall": t_parts,
                    "merge_wall": m_wall,
                    "part_startup_mean": sum(startup) / len(startup),
                    "part_render_mean": sum(pr for _, pr in part_times) / len(part_times),
                    "part_render_max": max(pr for _, pr in part_times),
                    "ratio": f_wall / w_wall,
                    "identical": same,
                }
            )
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    print(f"{a.scene} {' '.join(flags)}: {a.parts} parts by {a.by} of {spp} spp, {a.jobs} at a time, 1 thread each")
    print("| run | whole (s) | of it render | farm (s) | parts | merge | part start-up | part render mean/max | farm/whole | EXR |")
    print("|---|---:|---:|---:|---:|---:|---:|---:|---:|---|")
    for x in rows:
        print(
            f"| {x['run']} | {x['whole_wall']:.2f} | {x['whole_render']:.2f} | {x['farm_wall']:.2f} | "
            f"{x['parts_wall']:.2f} | {x['merge_wall']:.2f} | {x['part_startup_mean']:.2f} | "
            f"{x['part_render_mean']:.2f}/{x['part_render_max']:.2f} | {x['ratio']:.3f} | {'identical' if x['identical'] else 'DIFFERENT'} |"
        )
    if a.json:
        print(json.dumps(rows))
    if not all(x["identical"] for x in rows):
        sys.exit("the merged EXR differs from the whole render's")


if __name__ == "__main__":
    main()
