#!/usr/bin/env python3
"""Loading speed of third-party scenes: `prism check` against Mitsuba 3's
`load_file` of the same file, each a whole process (start-up, parse, build,
meshes, textures, BVH), timed side by side in one run.

    bench/interop_load.py [--prism target/release/prism] [--python PY] [--runs N]

PY is a Python with `mitsuba` installed (`pip install mitsuba`); the
`llvm_ad_rgb` variant also needs Debian's libllvm19 and DRJIT_LIBLLVM_PATH.
Scenes: every Mitsuba test scene and Cornell box in ../shared/interop, and
Bitterli's Cornell box (Mitsuba 3 file). Prints a Markdown table of median
times (ms) and the ratio Mitsuba / Prism.
"""
import argparse, os, statistics, subprocess, sys, time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
SHARED = ROOT.parent / "shared" / "interop"


def scenes():
    out = []
    for p in sorted((SHARED / "mitsuba-data" / "tests" / "scenes").rglob("*.xml")):
        if "fragments" not in p.parts:
            out.append(p)
    out += [SHARED / "mitsuba-data" / "scenes" / "cbox" / "cbox.xml", SHARED / "bitterli" / "cornell-box" / "mitsuba" / "scene_v3.xml"]
    return out


def time_runs(cmd, runs, env=None):
    ts = []
    for _ in range(runs):
        t = time.perf_counter()
        r = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, env=env)
        ts.append(time.perf_counter() - t)
        if r.returncode != 0:
            return None, r.stderr.decode(errors="replace").strip().splitlines()[:1]
    return statistics.median(ts), None


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--prism", default=str(ROOT / "target" / "release" / "prism"))
    ap.add_argument("--python", default=sys.executable)
    ap.add_argument("--runs", type=int, default=5)
    a = ap.parse_args()
    env = dict(os.environ, DRJIT_LIBLLVM_PATH=os.environ.get("DRJIT_LIBLLVM_PATH", "/usr/lib/x86_64-linux-gnu/libLLVM.so.19.1"))
    print(f"CPU: {cpu()}; median of {a.runs} whole-process runs, ms\n")
    print("| scene | Prism check | Mitsuba scalar_rgb | ratio | Mitsuba llvm_ad_rgb | ratio |")
    print("|---|---|---|---|---|---|")
    for s in scenes():
        stem = s.stem
        # The test scenes read `spp` and `integrator` from `-D` (the suffix is the integrator).
        defs = []
        integrator = stem.rsplit("_", 1)[-1]
        if "tests" in s.parts:
            defs = [("integrator", integrator), ("spp", "4")]
        p_cmd = [a.prism, "check", str(s), "--lenient"] + sum((["-D", f"{k}={v}"] for k, v in defs), [])
        pt, perr = time_runs(p_cmd, a.runs)
        row = [str(s.relative_to(SHARED)), fmt(pt, perr)]
        for variant in ["scalar_rgb", "llvm_ad_rgb"]:
            kw = ", ".join(f"{k}={v!r}" for k, v in defs)
            code = f"import mitsuba as mi; mi.set_variant('{variant}'); mi.load_file({str(s)!r}{', ' if kw else ''}{kw})"
            mt, merr = time_runs([a.python, "-c", code], a.runs, env)
            row += [fmt(mt, merr), f"{mt / pt:.1f}×" if pt and mt else "–"]
        print("| " + " | ".join(row) + " |")


def fmt(t, err):
    return f"{t * 1e3:.0f}" if t is not None else f"failed ({err[0][:40] if err else ''})"


def cpu():
    try:
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return "unknown"


if __name__ == "__main__":
    main()
