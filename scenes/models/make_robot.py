#!/usr/bin/env python3
"""Writes robot.gltf beside this script: a little waving robot for Prism's glTF showcase.

A node hierarchy of joints (translation + rotation) whose children are parts (scaled
meshes), so a joint's turn carries everything below it. Three shapes are reused by many
nodes (a box, a sphere, a two-primitive cylinder), with four metallic-roughness materials.
The box's vertices are interleaved (byteStride 32); the head uses a `matrix` instead of
TRS. One embedded base64 buffer, so the model is a single file. Regenerate with

    python3 scenes/models/make_robot.py

The output is deterministic (no dependencies beyond the standard library).
"""

import base64
import json
import math
import struct
from pathlib import Path

buffer = bytearray()
views = []
accessors = []


def view(data, stride=None):
    while len(buffer) % 4:
        buffer.append(0)
    v = {"buffer": 0, "byteOffset": len(buffer), "byteLength": len(data)}
    if stride:
        v["byteStride"] = stride
    buffer.extend(data)
    views.append(v)
    return len(views) - 1


def accessor(v, offset, component, kind, count, lo=None, hi=None):
    a = {"bufferView": v, "byteOffset": offset, "componentType": component, "type": kind, "count": count}
    if lo is not None:
        a["min"], a["max"] = lo, hi
    accessors.append(a)
    return len(accessors) - 1


def bounds(points):
    return [min(p[k] for p in points) for k in range(3)], [max(p[k] for p in points) for k in range(3)]


def floats(rows, kind):
    v = view(b"".join(struct.pack("<%df" % len(r), *r) for r in rows))
    lo, hi = bounds(rows) if kind == "VEC3" else (None, None)
    return accessor(v, 0, 5126, kind, len(rows), lo, hi)


def indices(tris):
    flat = [i for t in tris for i in t]
    return accessor(view(struct.pack("<%dH" % len(flat), *flat)), 0, 5123, "SCALAR", len(flat))


def box():
    """A unit cube (±0.5), 4 vertices per face, interleaved position/normal/uv."""
    verts, tris = [], []
    for axis in range(3):
        for sign in (1, -1):
            n = [0.0, 0.0, 0.0]
            n[axis] = float(sign)
            u_axis, v_axis = [(1, 2), (2, 0), (0, 1)][axis]
            base = len(verts)
            for du, dv in ((-1, -1), (1, -1), (1, 1), (-1, 1)):
                p = [0.0, 0.0, 0.0]
                p[axis] = 0.5 * sign
                p[u_axis] = 0.5 * du * sign
                p[v_axis] = 0.5 * dv
                # glTF uv: origin top-left, so v grows downward.
                verts.append((p, n, [0.5 + 0.5 * du, 0.5 - 0.5 * dv]))
            tris += [(base, base + 1, base + 2), (base, base + 2, base + 3)]
    data = b"".join(struct.pack("<8f", *p, *n, *uv) for p, n, uv in verts)
    v = view(data, stride=32)
    lo, hi = bounds([p for p, _, _ in verts])
    pos = accessor(v, 0, 5126, "VEC3", len(verts), lo, hi)
    nor = accessor(v, 12, 5126, "VEC3", len(verts))
    uv = accessor(v, 24, 5126, "VEC2", len(verts))
    return {"POSITION": pos, "NORMAL": nor, "TEXCOORD_0": uv}, indices(tris)


def sphere(seg=16, rings=10):
    """A unit UV sphere with smooth normals."""
    pos, uvs, tris = [], [], []
    for r in range(rings + 1):
        theta = math.pi * r / rings
        for s in range(seg + 1):
            phi = 2 * math.pi * s / seg
            pos.append([math.sin(theta) * math.sin(phi), math.cos(theta), math.sin(theta) * math.cos(phi)])
            uvs.append([s / seg, r / rings])
    for r in range(rings):
        for s in range(seg):
            a, b = r * (seg + 1) + s, (r + 1) * (seg + 1) + s
            if r > 0:
                tris.append((a, b, a + 1))
            if r < rings - 1:
                tris.append((a + 1, b, b + 1))
    attrs = {"POSITION": floats(pos, "VEC3"), "NORMAL": floats(pos, "VEC3"), "TEXCOORD_0": floats(uvs, "VEC2")}
    return attrs, indices(tris)


def cylinder(seg=16):
    """A unit cylinder (radius 1, y from −1 to 1): sides and caps as two primitives."""
    pos, nor, tris = [], [], []
    for s in range(seg + 1):
        phi = 2 * math.pi * s / seg
        x, z = math.sin(phi), math.cos(phi)
        pos += [[x, -1.0, z], [x, 1.0, z]]
        nor += [[x, 0.0, z], [x, 0.0, z]]
    for s in range(seg):
        a = 2 * s
        tris += [(a, a + 2, a + 1), (a + 1, a + 2, a + 3)]
    sides = {"POSITION": floats(pos, "VEC3"), "NORMAL": floats(nor, "VEC3")}, indices(tris)
    pos, nor, tris = [], [], []
    for y in (-1.0, 1.0):
        centre = len(pos)
        pos.append([0.0, y, 0.0])
        nor.append([0.0, y, 0.0])
        for s in range(seg):
            phi = 2 * math.pi * s / seg
            pos.append([math.sin(phi), y, math.cos(phi)])
            nor.append([0.0, y, 0.0])
        for s in range(seg):
            a, b = centre + 1 + s, centre + 1 + (s + 1) % seg
            tris.append((centre, a, b) if y > 0 else (centre, b, a))
    caps = {"POSITION": floats(pos, "VEC3"), "NORMAL": floats(nor, "VEC3")}, indices(tris)
    return sides, caps


PAINT, STEEL, RUBBER, LAMP = range(4)
materials = [
    {"name": "paint", "pbrMetallicRoughness": {"baseColorFactor": [0.8, 0.12, 0.08, 1], "metallicFactor": 0.0,
                                               "roughnessFactor": 0.35}},
    {"name": "steel", "pbrMetallicRoughness": {"baseColorFactor": [0.75, 0.76, 0.78, 1], "metallicFactor": 1.0,
                                               "roughnessFactor": 0.3}},
    {"name": "rubber", "pbrMetallicRoughness": {"baseColorFactor": [0.05, 0.05, 0.06, 1], "metallicFactor": 0.0,
                                                "roughnessFactor": 0.9}},
    {"name": "lamp", "pbrMetallicRoughness": {"baseColorFactor": [1.0, 0.85, 0.3, 1], "metallicFactor": 0.0,
                                              "roughnessFactor": 0.1}},
]

box_attrs, box_idx = box()
sphere_attrs, sphere_idx = sphere()
(side_attrs, side_idx), (cap_attrs, cap_idx) = cylinder()


def prim(attrs, idx, material):
    return {"attributes": attrs, "indices": idx, "material": material}


meshes = [
    {"name": "paint box", "primitives": [prim(box_attrs, box_idx, PAINT)]},
    {"name": "steel box", "primitives": [prim(box_attrs, box_idx, STEEL)]},
    {"name": "rubber box", "primitives": [prim(box_attrs, box_idx, RUBBER)]},
    {"name": "joint", "primitives": [prim(sphere_attrs, sphere_idx, STEEL)]},
    {"name": "eye", "primitives": [prim(sphere_attrs, sphere_idx, LAMP)]},
    {"name": "rod", "primitives": [prim(side_attrs, side_idx, STEEL), prim(cap_attrs, cap_idx, RUBBER)]},
]
PAINT_BOX, STEEL_BOX, RUBBER_BOX, JOINT, EYE, ROD = range(len(meshes))

nodes = []


def node(name, children=(), **props):
    n = {"name": name, **props}
    if children:
        n["children"] = list(children)
    nodes.append(n)
    return len(nodes) - 1


def part(name, mesh, scale, at=(0, 0, 0)):
    return node(name, mesh=mesh, translation=list(at), scale=list(scale))


def quat(axis, degrees):
    h = math.radians(degrees) / 2
    x, y, z = axis
    return [x * math.sin(h), y * math.sin(h), z * math.sin(h), math.cos(h)]


def leg(side, swing, bend):
    s = "LR"[side < 0]
    knee = node(f"knee {s}", [
        part(f"knee ball {s}", JOINT, (0.085,) * 3),
        part(f"shin {s}", PAINT_BOX, (0.12, 0.38, 0.12), (0, -0.22, 0)),
        part(f"foot {s}", RUBBER_BOX, (0.16, 0.06, 0.28), (0, -0.42, 0.05)),
    ], translation=[0, -0.44, 0], rotation=quat((1, 0, 0), bend))
    return node(f"hip {s}", [
        part(f"thigh {s}", STEEL_BOX, (0.13, 0.4, 0.13), (0, -0.2, 0)), knee,
    ], translation=[0.15 * side, -0.08, 0], rotation=quat((1, 0, 0), swing))


def arm(side, raise_deg, bend):
    s = "LR"[side < 0]
    elbow = node(f"elbow {s}", [
        part(f"elbow ball {s}", JOINT, (0.075,) * 3),
        part(f"forearm {s}", PAINT_BOX, (0.1, 0.3, 0.1), (0, -0.18, 0)),
        part(f"hand {s}", JOINT, (0.08,) * 3, (0, -0.37, 0)),
    ], translation=[0, -0.38, 0], rotation=quat((1, 0, 0), bend))
    return node(f"shoulder {s}", [
        part(f"shoulder ball {s}", JOINT, (0.1,) * 3),
        part(f"upper arm {s}", STEEL_BOX, (0.12, 0.34, 0.12), (0, -0.19, 0)), elbow,
    ], translation=[0.39 * side, 0.6, 0], rotation=quat((0, 0, 1), raise_deg * side))


# The head as a column-major matrix: scale (0.36, 0.3, 0.3) then move up 0.24.
head = node("head", mesh=STEEL_BOX, matrix=[0.36, 0, 0, 0, 0, 0.3, 0, 0, 0, 0, 0.3, 0, 0, 0.24, 0, 1])
neck = node("neck", [
    part("neck rod", ROD, (0.06, 0.06, 0.06), (0, 0.04, 0)),
    head,
    part("eye L", EYE, (0.045,) * 3, (0.08, 0.27, 0.15)),
    part("eye R", EYE, (0.045,) * 3, (-0.08, 0.27, 0.15)),
    part("antenna", ROD, (0.012, 0.1, 0.012), (0, 0.48, 0)),
    part("antenna tip", EYE, (0.03,) * 3, (0, 0.6, 0)),
], translation=[0, 0.68, 0], rotation=quat((0, 1, 0), 15))
spine = node("spine", [
    part("torso", PAINT_BOX, (0.6, 0.6, 0.34), (0, 0.35, 0)),
    part("chest plate", STEEL_BOX, (0.36, 0.26, 0.04), (0, 0.4, 0.18)),
    neck, arm(1, 130, -35), arm(-1, 12, -20),
], translation=[0, 0.08, 0])
hips = node("hips", [
    part("pelvis", STEEL_BOX, (0.46, 0.16, 0.28)), leg(1, 18, -25), leg(-1, -12, -8), spine,
], translation=[0, 0.95, 0])
robot = node("robot", [hips], rotation=quat((0, 1, 0), -25))

doc = {
    "asset": {"version": "2.0", "generator": "Prism scenes/models/make_robot.py"},
    "scene": 0,
    "scenes": [{"name": "robot", "nodes": [robot]}],
    "nodes": nodes,
    "meshes": meshes,
    "materials": materials,
    "accessors": accessors,
    "bufferViews": views,
    "buffers": [{"byteLength": len(buffer),
                 "uri": "data:application/octet-stream;base64," + base64.b64encode(bytes(buffer)).decode()}],
}
out = Path(__file__).with_name("robot.gltf")
out.write_text(json.dumps(doc, indent=1) + "\n")
print(f"{out}: {out.stat().st_size} bytes, {len(nodes)} nodes, {len(meshes)} meshes")
