#!/usr/bin/env python3
"""Writes a small glTF scene for comparing KHR_materials_volume with Cycles
(bench/gltf_cycles.py): just above a white floor, two smooth glass cubes of index 1.5 that
bound volumes (thicknessFactor 1), one clear and one absorbing (attenuationColor
(0.8, 0.5, 0.2) at attenuationDistance 0.5), with a red box behind them seen through
the glass.

    bench/gltf_volume_model.py OUT.gltf

Nothing but the Python standard library; the buffer is embedded as a data URI.
"""
import base64
import json
import struct
import sys


def box(lo, hi):
    """Positions, normals and indices of an axis-aligned box, 4 vertices per face."""
    pos, nor, idx = [], [], []
    for axis in range(3):
        for side in (0, 1):
            n = [0.0, 0.0, 0.0]
            n[axis] = 1.0 if side else -1.0
            u, v = (axis + 1) % 3, (axis + 2) % 3
            base = len(pos)
            for a, b in ((0, 0), (1, 0), (1, 1), (0, 1)):
                p = [0.0, 0.0, 0.0]
                p[axis] = hi[axis] if side else lo[axis]
                p[u] = hi[u] if a else lo[u]
                p[v] = hi[v] if b else lo[v]
                pos.append(p)
                nor.append(n)
            # Counter-clockwise seen from outside.
            quad = [0, 1, 2, 0, 2, 3] if side else [0, 2, 1, 0, 3, 2]
            idx += [base + q for q in quad]
    return pos, nor, idx


def main():
    out = sys.argv[1]
    parts = [
        ("floor", box([-3, -0.05, -3], [3, 0, 3]), 0),
        # Raised off the floor: a face on the floor's would be two coincident surfaces.
        ("clear", box([-1.3, 0.05, -0.5], [-0.3, 1.05, 0.5]), 1),
        ("absorbing", box([0.3, 0.05, -0.5], [1.3, 1.05, 0.5]), 2),
        ("behind", box([-0.6, 0, -1.8], [0.6, 1.4, -1.2]), 3),
    ]
    blob = bytearray()
    views, accessors, meshes, nodes = [], [], [], []
    for name, (pos, nor, idx), material in parts:
        first = len(accessors)
        for data, kind, fmt in ((pos, "VEC3", "f"), (nor, "VEC3", "f"), (idx, "SCALAR", "I")):
            flat = [x for p in data for x in p] if kind == "VEC3" else data
            raw = struct.pack(f"<{len(flat)}{fmt}", *flat)
            views.append({"buffer": 0, "byteOffset": len(blob), "byteLength": len(raw)})
            blob += raw
            acc = {"bufferView": len(views) - 1, "componentType": 5126 if fmt == "f" else 5125,
                   "type": kind, "count": len(data)}
            if data is pos:
                acc["min"] = [min(p[k] for p in pos) for k in range(3)]
                acc["max"] = [max(p[k] for p in pos) for k in range(3)]
            accessors.append(acc)
        meshes.append({"name": name, "primitives": [{
            "attributes": {"POSITION": first, "NORMAL": first + 1}, "indices": first + 2, "material": material}]})
        nodes.append({"name": name, "mesh": len(meshes) - 1})

    def glass(name, volume):
        return {"name": name,
                "pbrMetallicRoughness": {"baseColorFactor": [1, 1, 1, 1], "metallicFactor": 0, "roughnessFactor": 0},
                "extensions": {"KHR_materials_transmission": {"transmissionFactor": 1},
                               "KHR_materials_volume": volume}}

    doc = {
        "asset": {"version": "2.0", "generator": "bench/gltf_volume_model.py"},
        "extensionsUsed": ["KHR_materials_transmission", "KHR_materials_volume"],
        "buffers": [{"byteLength": len(blob),
                     "uri": "data:application/octet-stream;base64," + base64.b64encode(bytes(blob)).decode()}],
        "bufferViews": views,
        "accessors": accessors,
        "materials": [
            {"name": "floor", "pbrMetallicRoughness": {"baseColorFactor": [0.8, 0.8, 0.8, 1], "metallicFactor": 0,
                                                       "roughnessFactor": 1}},
            glass("clear_glass", {"thicknessFactor": 1}),
            glass("absorbing_glass", {"thicknessFactor": 1, "attenuationDistance": 0.5,
                                      "attenuationColor": [0.8, 0.5, 0.2]}),
            {"name": "red", "pbrMetallicRoughness": {"baseColorFactor": [0.8, 0.1, 0.05, 1], "metallicFactor": 0,
                                                     "roughnessFactor": 0.6}},
        ],
        "meshes": meshes,
        "nodes": nodes,
        "scenes": [{"nodes": list(range(len(nodes)))}],
        "scene": 0,
    }
    with open(out, "w") as f:
        json.dump(doc, f)


if __name__ == "__main__":
    main()
