#!/usr/bin/env python3
"""Through the Python package: a cold load + render of a scene against a parameter
edit + render of the same built scene (no mesh or BVH built again), at 1 spp.

    bench/py_edit_timing.py [SCENE] [--size N] [--runs K]

Defaults: scenes/dragon.toml (scene M's 871k-triangle dragon) at its own 1024x1024, and
again at 256x256. Prints best of K for: load, first render, a material colour edit +
render, the dragon's transform edit + render. Needs `import prism` (pip install
./crates/prism-py).
"""
import argparse
import time
from pathlib import Path

import prism

ROOT = Path(__file__).resolve().parent.parent


def best(f, runs):
    times = []
    for _ in range(runs):
        t = time.perf_counter()
        f()
        times.append(time.perf_counter() - t)
    return min(times)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("scene", nargs="?", default=str(ROOT / "scenes/dragon.toml"))
    ap.add_argument("--runs", type=int, default=3)
    args = ap.parse_args()
    for size in (None, 256):
        kw = {} if size is None else {"width": size, "height": size}
        state = {}

        def cold():
            state["s"] = prism.load(args.scene, spp=1, **kw)
            state["load"] = time.perf_counter()
            state["s"].render()

        cold_s = best(cold, args.runs)
        s = state["s"]
        p = s.params
        colour = next(k for k in p if k.startswith("materials.") and p.kind(k) == "color")
        transform = next(k for k in p if k.startswith("objects.") and k.endswith(".transform"))
        flip = [0]

        def edit_colour():
            flip[0] ^= 1
            p[colour] = (0.8, 0.3, 0.2) if flip[0] else (0.2, 0.3, 0.8)
            s.render()

        def edit_transform():
            m = [list(r) for r in p[transform]]
            m[0][3] += 0.01
            p[transform] = m
            s.render()

        e_c = best(edit_colour, args.runs)
        e_t = best(edit_transform, args.runs)
        render_only = best(s.render, args.runs)
        w, h = s.width if size is None else size, s.height if size is None else size
        print(f"{Path(args.scene).name} {w}x{h}, 1 spp, best of {args.runs}: cold load + render {cold_s:.3f} s; "
              f"render alone {render_only:.3f} s; {colour} edit + render {e_c:.3f} s ({e_c / cold_s:.1%}); "
              f"{transform} edit + render {e_t:.3f} s ({e_t / cold_s:.1%})")


if __name__ == "__main__":
    main()
