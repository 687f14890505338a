#!/usr/bin/env python3
"""How long `prism` takes to load a textured glTF model of about 100k triangles:
decode the buffers and PNG textures, compute MikkTSpace tangents (the file has a
normal map and no TANGENT), build the textures and the BVH.

    bench/gltf_load.py [--prism target/release/prism] [--triangles 100000]
                       [--texture 2048] [--runs 5] [--out DIR]

It writes the model (a bumpy uv-sphere: POSITION, NORMAL, TEXCOORD_0, indices; a
TEXTURE×TEXTURE sRGB base colour PNG, a normal map and a metallic-roughness map of
the same size) to DIR, then times `prism render` of it at one pixel and one sample
(whole process: start-up, load, a one-ray render, writing the pixel), best and median
of RUNS. Nothing but the Python standard library.
"""
import argparse
import json
import math
import statistics
import struct
import subprocess
import time
import zlib
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def png(width, height, pixel):
    """An 8-bit RGB PNG whose pixel (x, y) is `pixel(x, y)`."""
    rows = bytearray()
    for y in range(height):
        rows.append(0)
        for x in range(width):
            rows.extend(pixel(x, y))

    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))

    header = struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0)
    return b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header) + chunk(b"IDAT", zlib.compress(bytes(rows), 6)) + \
        chunk(b"IEND", b"")


def sphere(triangles):
    """A uv-sphere of about `triangles` triangles, radius 1 with a ripple."""
    rings = max(3, int(math.sqrt(triangles / 4)))
    segments = 2 * rings
    pos, nor, uv, idx = [], [], [], []
    for i in range(rings + 1):
        v = i / rings
        theta = v * math.pi
        for j in range(segments + 1):
            u = j / segments
            phi = u * 2 * math.pi
            n = (math.sin(theta) * math.cos(phi), math.cos(theta), math.sin(theta) * math.sin(phi))
            r = 1.0 + 0.02 * math.sin(12 * phi) * math.sin(8 * theta)
            pos.append(tuple(r * c for c in n))
            nor.append(n)
            uv.append((u, v))
    for i in range(rings):
        for j in range(segments):
            a = i * (segments + 1) + j
            b = a + segments + 1
            idx += [a, b, a + 1, a + 1, b, b + 1]
    return pos, nor, uv, idx


def write_model(out, triangles, size):
    out.mkdir(parents=True, exist_ok=True)
    pos, nor, uv, idx = sphere(triangles)
    blob = bytearray()
    views, accessors = [], []

    def add(fmt, items, kind, comp, count, target, extra=None):
        while len(blob) % 4:
            blob.append(0)
        start = len(blob)
        for it in items:
            blob.extend(struct.pack(fmt, *it) if isinstance(it, tuple) else struct.pack(fmt, it))
        views.append({"buffer": 0, "byteOffset": start, "byteLength": len(blob) - start, "target": target})
        acc = {"bufferView": len(views) - 1, "componentType": comp, "count": count, "type": kind}
        acc.update(extra or {})
        accessors.append(acc)

    lo = [min(p[k] for p in pos) for k in range(3)]
    hi = [max(p[k] for p in pos) for k in range(3)]
    add("<3f", pos, "VEC3", 5126, len(pos), 34962, {"min": lo, "max": hi})
    add("<3f", nor, "VEC3", 5126, len(nor), 34962)
    add("<2f", uv, "VEC2", 5126, len(uv), 34962)
    add("<I", idx, "SCALAR", 5125, len(idx), 34963)
    (out / "model.bin").write_bytes(bytes(blob))
    s = size
    (out / "base.png").write_bytes(png(s, s, lambda x, y: (
        (x * 255 // s), (y * 255 // s), 128 if ((x // 64) + (y // 64)) % 2 else 32)))
    (out / "normal.png").write_bytes(png(s, s, lambda x, y: (
        128 + int(60 * math.sin(x * 0.05)), 128 + int(60 * math.cos(y * 0.05)), 230)))
    (out / "mr.png").write_bytes(png(s, s, lambda x, y: (0, 40 + (x * 200 // s), 255 if (y // 128) % 2 else 0)))
    doc = {
        "asset": {"version": "2.0", "generator": "prism bench/gltf_load.py"},
        "scene": 0,
        "scenes": [{"nodes": [0]}],
        "nodes": [{"mesh": 0}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "NORMAL": 1, "TEXCOORD_0": 2}, "indices": 3,
                                    "material": 0}]}],
        "materials": [{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0},
                                                "metallicRoughnessTexture": {"index": 2}},
                       "normalTexture": {"index": 1}}],
        "textures": [{"source": 0}, {"source": 1}, {"source": 2}],
        "images": [{"uri": "base.png"}, {"uri": "normal.png"}, {"uri": "mr.png"}],
        "buffers": [{"uri": "model.bin", "byteLength": len(blob)}],
        "bufferViews": views,
        "accessors": accessors,
    }
    path = out / "model.gltf"
    path.write_text(json.dumps(doc))
    return path, len(idx) // 3


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--prism", default=str(ROOT / "target/release/prism"))
    ap.add_argument("--triangles", type=int, default=100_000)
    ap.add_argument("--texture", type=int, default=2048)
    ap.add_argument("--runs", type=int, default=5)
    ap.add_argument("--out", default=str(ROOT / "bench-out/gltf-load"))
    args = ap.parse_args()
    out = Path(args.out)
    model, tris = write_model(out, args.triangles, args.texture)
    times = []
    for _ in range(args.runs):
        t = time.perf_counter()
        subprocess.run([args.prism, "render", str(model), "-o", str(out / "one.exr"), "--width", "1", "--height", "1",
                        "--spp", "1", "--quiet"], check=True)
        times.append(time.perf_counter() - t)
    print(f"{model}: {tris} triangles, three {args.texture}² PNG textures (base colour, normal, metallic-roughness)")
    print(f"whole process, {args.runs} runs: best {min(times):.3f} s, median {statistics.median(times):.3f} s")


if __name__ == "__main__":
    main()
