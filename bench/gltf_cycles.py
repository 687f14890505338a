#!/usr/bin/env python3
"""glTF files rendered by Prism's path tracer and by Blender 3.4's Cycles (through
Blender's own glTF importer) with the same camera, lights, resolution and samples,
compared side by side.

    bench/gltf_cycles.py [--prism target/release/prism] [--blender blender]
                         [--size 256] [--spp 256] [--out DIR] [--volume spec|blender]
                         [MODEL...]

Each model is framed by a camera fitted to its bounds (the Blender side computes it
from the imported scene and writes it down, so both renderers use the same one), lit
by a uniform grey sky and an ideal sun (angle 0), both of which Prism and Cycles
define alike (Cycles' sun strength is irradiance, as Prism's directional intensity).
Cycles runs unbiased: no clamping, no glossy blur, no denoiser, a one-pixel box filter.
The file's own lights are left out on both sides.

Prints a Markdown table: mean per channel of each image, the relative difference of
Prism's means to Cycles', RMSE, FLIP (`prism compare`), and the times: Prism's load
(decode, tangents, BVH) and render, Blender's import and Cycles' render (Blender's
start-up excluded). Images go to DIR (default bench-out/gltf-cycles/), with a
side-by-side PNG per model (Cycles left, Prism right).

`--volume spec` (the default) sets the Volume Absorption node Blender's importer makes for
KHR_materials_volume to the specification's absorption, -ln(c)/d, rather than the node's own
(1 - c)/d; `--volume blender` keeps the importer's. `bench/gltf_volume_model.py` writes a model
that uses it.

Needs Debian's `blender` and `python3-numpy` (the script restores the numpy aliases
Blender 3.4's importer uses).
"""
import argparse
import json
import os
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
SHARED = ROOT.parent / "shared"
ASSIMP = Path("/usr/share/assimp/models/glTF2")
DEFAULT_MODELS = [
    SHARED / "data/gltf/Box/Box.gltf",
    SHARED / "data/gltf/BoxTextured/BoxTextured.gltf",
    ASSIMP / "2CylinderEngine-glTF-Binary/2CylinderEngine.glb",
    ASSIMP / "ClearCoat-glTF/ClearCoatTest.gltf",
    ASSIMP / "textureTransform/TextureTransformTest.gltf",
    ASSIMP / "BoxTexcoords-glTF/boxTexcoords.gltf",
    ASSIMP / "glTF-Sample-Models/AnimatedMorphCube-glTF/AnimatedMorphCube.gltf",
]

SKY = 0.5
SUN_DIR = (-0.4, -1.0, -0.6)  # the way the light travels (glTF axes, y up)
SUN_E = 2.0
BOUNCES = 16


def toml_scene(model, cam, size, spp):
    """Prism's scene: the same camera, sky and sun, the model by file."""
    vec = lambda v: "[" + ", ".join(repr(float(x)) for x in v) + "]"  # noqa: E731
    return f"""# Written by bench/gltf_cycles.py: {model.name} as Cycles renders it.
[render]
width = {size}
height = {size}
spp = {spp}
integrator = "path"
max_depth = {BOUNCES + 1}
filter = "box"
sampling = "sobol"

[camera]
eye = {vec(cam['eye'])}
look_at = {vec(cam['look_at'])}
up = {vec(cam['up'])}
fov = {cam['fov']}

[[lights]]
type = "environment"
color = [{SKY}, {SKY}, {SKY}]

[[lights]]
type = "directional"
direction = {vec(SUN_DIR)}
intensity = {SUN_E}

[[objects]]
type = "mesh"
file = {json.dumps(str(model.resolve()))}
"""


def run(cmd):
    # Blender's embedded Python finds its prefix through `python3` on PATH: keep a
    # pyenv or virtualenv interpreter (whose site lacks Debian's numpy) out of it.
    path = os.pathsep.join(p for p in os.environ.get("PATH", "").split(os.pathsep)
                           if ".pyenv" not in p and "/venv" not in p and "VIRTUAL_ENV" not in p)
    env = {k: v for k, v in os.environ.items() if not k.startswith(("PYENV", "VIRTUAL_ENV", "PYTHONHOME"))}
    env["PATH"] = path
    t = time.perf_counter()
    r = subprocess.run(cmd, capture_output=True, text=True, env=env)
    dt = time.perf_counter() - t
    if r.returncode != 0:
        tail = (r.stderr or r.stdout).strip().splitlines()[-3:]
        raise RuntimeError(f"{cmd[0]} failed ({r.returncode}): " + " | ".join(tail))
    return r, dt


def one(model, args, out):
    stem = model.stem
    cy_exr, cy_json = out / f"{stem}-cycles.exr", out / f"{stem}-cycles.json"
    blender = [
        args.blender, "-b", "--factory-startup", "--python-exit-code", "1", "--python", str(ROOT / "bench/gltf_cycles_blender.py"), "--",
        str(model.resolve()), str(cy_exr), str(cy_json), str(args.size), str(args.size), str(args.spp),
        str(BOUNCES), str(SKY), ",".join(map(str, SUN_DIR)), str(SUN_E), args.volume,
    ]
    run(blender)
    cam = json.loads(cy_json.read_text())
    scene = out / f"{stem}.toml"
    scene.write_text(toml_scene(model, cam, args.size, args.spp))
    pr_exr = out / f"{stem}-prism.exr"
    t = time.perf_counter()
    r, _ = run([args.prism, "render", str(scene), "-o", str(pr_exr), "--quiet"])
    prism_total = time.perf_counter() - t
    # Load alone: the same scene at one pixel and one sample.
    t = time.perf_counter()
    run([args.prism, "render", str(scene), "-o", str(out / f"{stem}-load.exr"), "--width", "1", "--height", "1",
         "--spp", "1", "--quiet"])
    prism_load = time.perf_counter() - t
    r, _ = run([args.prism, "compare", str(cy_exr), str(pr_exr), "--json", "--diff", str(out / f"{stem}-flip.png")])
    cmp = json.loads(r.stdout)
    run([args.blender, "-b", "--factory-startup", "--python-exit-code", "1", "--python", str(ROOT / "bench/gltf_cycles_blender.py"), "--",
         "--combine", str(out / f"{stem}-side.png"), str(cy_exr), str(pr_exr)])
    return cam, cmp, prism_load, prism_total


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--prism", default=str(ROOT / "target/release/prism"))
    ap.add_argument("--blender", default="blender")
    ap.add_argument("--size", type=int, default=256)
    ap.add_argument("--spp", type=int, default=256)
    ap.add_argument("--out", default=str(ROOT / "bench-out/gltf-cycles"))
    ap.add_argument("--volume", choices=["spec", "blender"], default="spec",
                    help="KHR_materials_volume's absorption in Cycles: the specification's -ln(c)/d (default) "
                         "or Blender's importer's (1 - c)/d")
    ap.add_argument("models", nargs="*")
    args = ap.parse_args()
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    models = [Path(m) for m in args.models] or [m for m in DEFAULT_MODELS if m.exists()]
    print(f"{args.size}x{args.size}, {args.spp} spp, sky {SKY}, sun {SUN_E} along {SUN_DIR}, {BOUNCES} bounces\n")
    print("| model | tris | Cycles mean (R, G, B) | Prism − Cycles (R, G, B) | RMSE | FLIP | "
          "Prism load s | Prism render s | Blender import s | Cycles render s |")
    print("|---|---:|---|---|---:|---:|---:|---:|---:|---:|")
    for model in models:
        try:
            cam, c, load, total = one(model, args, out)
        except RuntimeError as e:
            print(f"| {model.name} | — | failed: {e} |")
            continue
        ref, test = c["mean_reference"], c["mean_test"]
        rel = [(t - r) / r * 100 if r else float("nan") for r, t in zip(ref, test)]
        print(f"| {model.name} | {cam['triangles']} | {', '.join(f'{x:.4f}' for x in ref)} | "
              f"{', '.join(f'{x:+.2f} %' for x in rel)} | {c['rmse']:.4f} | {c['flip']:.4f} | "
              f"{load:.2f} | {max(0.0, total - load):.2f} | {cam['import_s']:.2f} | {cam['render_s']:.2f} |")
        sys.stdout.flush()


if __name__ == "__main__":
    main()
