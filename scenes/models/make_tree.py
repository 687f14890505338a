#!/usr/bin/env python3
"""Writes tree.obj + tree.mtl: a low-poly fir (three stacked cones on a trunk),
with vertex normals, two materials. Run from this folder: python3 make_tree.py"""
import math

SEG = 24
out = ["# low-poly fir for Prism's instancing showcase (made by make_tree.py)", "mtllib tree.mtl"]
v, vn = [], []

def add_v(p):
    v.append(p)
    return len(v)

def add_n(n):
    l = math.sqrt(sum(c * c for c in n)) or 1.0
    vn.append(tuple(c / l for c in n))
    return len(vn)

faces = {"bark": [], "needles": []}

def cylinder(r, y0, y1, mat):
    ring0, ring1, norms = [], [], []
    for i in range(SEG):
        a = 2 * math.pi * i / SEG
        ring0.append(add_v((r * math.cos(a), y0, r * math.sin(a))))
        ring1.append(add_v((r * math.cos(a), y1, r * math.sin(a))))
        norms.append(add_n((math.cos(a), 0, math.sin(a))))
    for i in range(SEG):
        j = (i + 1) % SEG
        faces[mat].append([(ring0[i], norms[i]), (ring0[j], norms[j]), (ring1[j], norms[j]), (ring1[i], norms[i])])

def cone(r, y0, h, mat):
    apex = add_v((0, y0 + h, 0))
    base, norms = [], []
    slope = r / h
    for i in range(SEG):
        a = 2 * math.pi * i / SEG
        base.append(add_v((r * math.cos(a), y0, r * math.sin(a))))
        norms.append(add_n((math.cos(a), slope, math.sin(a))))
    up = add_n((0, 1, 0))
    down = add_n((0, -1, 0))
    centre = add_v((0, y0, 0))
    for i in range(SEG):
        j = (i + 1) % SEG
        faces[mat].append([(base[j], norms[j]), (base[i], norms[i]), (apex, up)])
        faces[mat].append([(base[i], down), (base[j], down), (centre, down)])

cylinder(0.08, 0.0, 0.45, "bark")
cone(0.55, 0.35, 0.7, "needles")
cone(0.43, 0.7, 0.6, "needles")
cone(0.3, 1.02, 0.5, "needles")

out += [f"v {x:.5f} {y:.5f} {z:.5f}" for x, y, z in v]
out += [f"vn {x:.5f} {y:.5f} {z:.5f}" for x, y, z in vn]
for mat, fs in faces.items():
    out.append(f"g {mat}")
    out.append(f"usemtl {mat}")
    for f in fs:
        out.append("f " + " ".join(f"{a}//{b}" for a, b in f))
open("tree.obj", "w").write("\n".join(out) + "\n")
open("tree.mtl", "w").write(
    "# materials of tree.obj\n"
    "newmtl bark\nKd 0.35 0.2 0.1\nKs 0.05 0.05 0.05\nNs 10\n\n"
    "newmtl needles\nKd 0.12 0.42 0.16\nKs 0.15 0.15 0.15\nNs 30\n"
)
