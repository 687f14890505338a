#!/usr/bin/env python3
"""`prism merge` of many parts of a large image: its wall time and peak memory.

    bench/farm_merge.py --by samples          # 64 sample ranges of a 3840x2160 render
    bench/farm_merge.py --by tiles            # 64 bands of rows
    bench/farm_merge.py --by both             # 8 bands x 8 sample ranges

The parts are renders of SCENE (default scene W, cheap to trace) at the
given size, with `--samples`/`--crop`, two at a time; then `prism merge` runs
REPS times and its best and median wall time and its peak resident memory
(from wait4) are printed beside the size of one part's film and of all parts.
The merged EXR is compared byte for byte with a render of the whole.
Mind the disk: 64 sample-range parts of a 4K image are about 15 GB.
"""

import argparse
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from concurrent.futures import ThreadPoolExecutor


def timed(cmd):
    """Wall seconds and peak RSS (bytes) of a command."""
    t = time.perf_counter()
    p = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    _, status, usage = os.wait4(p.pid, 0)
    wall = time.perf_counter() - t
    err = p.stderr.read().decode()
    p.stderr.close()
    if os.waitstatus_to_exitcode(status) != 0:
        sys.exit(f"failed: {' '.join(cmd)}\n{err}")
    return wall, usage.ru_maxrss * 1024


def split(n, total):
    return [(i * total // n, (i + 1) * total // n) for i in range(n)]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--scene", default="scenes/whitted.toml")
    ap.add_argument("--prism", default="target/release/prism")
    ap.add_argument("--width", type=int, default=3840)
    ap.add_argument("--height", type=int, default=2160)
    ap.add_argument("--spp", type=int, default=64)
    ap.add_argument("--parts", type=int, default=64)
    ap.add_argument("--by", choices=["samples", "tiles", "both"], default="samples")
    ap.add_argument("--reps", type=int, default=3)
    ap.add_argument("--dir", help="where the parts go (default: a temporary folder)")
    a = ap.parse_args()
    flags = ["--width", str(a.width), "--height", str(a.height), "--spp", str(a.spp)]
    if a.by == "samples":
        grid = [((0, a.height), s) for s in split(a.parts, a.spp)]
    elif a.by == "tiles":
        grid = [(r, (0, a.spp)) for r in split(a.parts, a.height)]
    else:
        t = max(d for d in range(1, int(a.parts**0.5) + 1) if a.parts % d == 0)
        grid = [(r, s) for r in split(t, a.height) for s in split(a.parts // t, a.spp)]
    tmp = a.dir or tempfile.mkdtemp(prefix="prism-merge-bench-")
    os.makedirs(tmp, exist_ok=True)
    try:
        cmds, parts = [], []
        for i, ((y0, y1), (s0, s1)) in enumerate(grid):
            out = os.path.join(tmp, f"p{i:03}.exr")
            parts.append(out + ".ckpt")
            cmd = [a.prism, "render", a.scene, "-o", out, "-q", "-t", "1", *flags, "--samples", f"{s0}..{s1}"]
            if (y0, y1) != (0, a.height):
                cmd += ["--crop", f"0,{y0},{a.width},{y1}"]
            if not os.path.exists(out + ".ckpt"):
                cmds.append(cmd)
        t = time.perf_counter()
        with ThreadPoolExecutor(2) as pool:
            list(pool.map(timed, cmds))
        print(f"rendered {len(cmds)} parts in {time.perf_counter() - t:.1f} s")
        merged = os.path.join(tmp, "merged.exr")
        runs = [timed([a.prism, "merge", *parts, "-o", merged, "-q"]) for _ in range(a.reps)]
        walls = sorted(w for w, _ in runs)
        peak = max(m for _, m in runs)
        sizes = [os.path.getsize(p) for p in parts]
        whole = os.path.join(tmp, "whole.exr")
        if not os.path.exists(whole):
            timed([a.prism, "render", a.scene, "-o", whole, "-q", *flags])
        same = open(whole, "rb").read() == open(merged, "rb").read()
        film = a.width * a.height * (4 + 24)
        print(
            f"{a.by}: {len(parts)} parts of {a.width}x{a.height}, {a.spp} spp: merge best {walls[0]:.2f} s, "
            f"median {statistics.median(walls):.2f} s, peak RSS {peak / 2**20:.0f} MiB; one full film of one "
            f"block {film / 2**20:.0f} MiB, the largest part {max(sizes) / 2**20:.0f} MiB, all parts "
            f"{sum(sizes) / 2**20:.0f} MiB; merged EXR {'identical to' if same else 'DIFFERENT from'} the whole render's"
        )
        if not same:
            sys.exit(1)
    finally:
        if not a.dir:
            shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    main()
