#!/usr/bin/env python3
"""Render time of third-party scenes at equal samples per pixel: `prism render`
against Mitsuba 3 (`llvm_ad_rgb`, and `scalar_rgb` with --scalar), each a whole
process, side by side in one run.

    bench/interop_render.py [--prism target/release/prism] [--python PY] [--spp N] [--scalar] [SCENE...]

Default scenes: the Mitsuba test scenes at Mitsuba's test spp (2e6 / pixels),
Mitsuba's Cornell box (cbox.xml) and Bitterli's (scene_v3.xml) at their own spp.
`--spp` renders every scene at N instead. PY needs `mitsuba`; llvm_ad_rgb needs
libllvm19 (DRJIT_LIBLLVM_PATH). Prints a Markdown table (seconds).
"""
import argparse, os, subprocess, sys, tempfile, time
from pathlib import Path

# The same scenes as the load benchmark.
from interop_load import SHARED, scenes as default_scenes

ROOT = Path(__file__).resolve().parent.parent
MI = r"""
import sys, mitsuba as mi
mi.set_variant(sys.argv[1])
kw = dict(a.split('=', 1) for a in sys.argv[3:])
s = mi.load_file(sys.argv[2], **kw)
img = mi.render(s)
import numpy as np
np.array(img)
"""


def run(cmd, env=None):
    t = time.perf_counter()
    r = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, env=env)
    dt = time.perf_counter() - t
    if r.returncode != 0:
        return None, r.stderr.decode(errors="replace").strip().splitlines()[-1:]
    return dt, None


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--prism", default=str(ROOT / "target" / "release" / "prism"))
    ap.add_argument("--python", default=sys.executable)
    ap.add_argument("--spp", type=int)
    ap.add_argument("--scalar", action="store_true")
    ap.add_argument("scenes", nargs="*")
    a = ap.parse_args()
    env = dict(os.environ, DRJIT_LIBLLVM_PATH=os.environ.get("DRJIT_LIBLLVM_PATH", "/usr/lib/x86_64-linux-gnu/libLLVM.so.19.1"))
    variants = ["llvm_ad_rgb"] + (["scalar_rgb"] if a.scalar else [])
    print("| scene | spp | Prism | " + " | ".join(f"Mitsuba {v} | ratio" for v in variants) + " |")
    print("|---|---|---|" + "---|---|" * len(variants))
    out = Path(tempfile.mkdtemp()) / "out.exr"
    for s in [Path(x) for x in a.scenes] or default_scenes():
        defs = {}
        if "tests" in s.parts:
            defs["integrator"] = s.stem.rsplit("_", 1)[-1]
            # Mitsuba's test spp: 2e6 / pixels (the reference's size).
            ref = next((s.parent / "refs").glob(s.stem.rsplit("_", 1)[0] + "_ref_rgb.exr"), None)
            if ref is not None and a.spp is None:
                w, h = exr_size(ref)
                defs["spp"] = str(max(1, 2_000_000 // (w * h)))
        if a.spp is not None:
            defs["spp"] = str(a.spp)
        dflags = sum((["-D", f"{k}={v}"] for k, v in defs.items() if k != "spp"), [])
        spp_flag = ["--spp", defs["spp"]] if "spp" in defs else []
        pt, perr = run([a.prism, "render", str(s), "-o", str(out), "--quiet"] + dflags + spp_flag)
        row = [str(s.relative_to(SHARED)) if SHARED in s.parents else str(s), defs.get("spp", "file"), f"{pt:.2f}" if pt else f"failed: {perr}"]
        for v in variants:
            kw = [f"{k}={val}" for k, val in defs.items()]
            mt, merr = run([a.python, "-c", MI, v, str(s)] + kw, env)
            row += [f"{mt:.2f}" if mt else f"failed: {merr}", f"{mt / pt:.2f}×" if pt and mt else "–"]
        print("| " + " | ".join(row) + " |", flush=True)


def exr_size(path):
    """Width and height from an OpenEXR header's dataWindow."""
    data = path.read_bytes()[:4096]
    i = data.find(b"dataWindow\x00box2i\x00")
    x0, y0, x1, y1 = (int.from_bytes(data[i + 21 + 4 * k : i + 25 + 4 * k], "little", signed=True) for k in range(4))
    return x1 - x0 + 1, y1 - y0 + 1


if __name__ == "__main__":
    main()
