#!/usr/bin/env python3
"""embree_table.py OUT MESH...

Summarises what bench/compare_embree.sh left in OUT as Markdown tables: per mesh and
category, Prism against Embree's single-ray API (rtcIntersect1 / rtcOccluded1 on the
MEDIUM BVH): rays, hits, sum_t, sum_prim, hash, pixels whose result differs, and
Mrays/s best / median with the ratio Prism / Embree; then the BVH builds.
Over several passes each tracer's best pass (highest best Mrays/s) counts, with the
median of that pass. Standard library only.
"""
import glob
import json
import os
import re
import sys

SINGLE = {"primary": "rtcIntersect1", "shadow": "rtcOccluded1", "bounce": "rtcIntersect1"}
CATS = ("primary", "shadow", "bounce")


def embree_pass(path):
    rows, build = {}, None
    for line in open(path):
        m = re.match(r"\s*medium (\w+)\s+(\w+)\s+thr=(\d+) rays=\s*(\d+)\s+best\s+([\d.]+) Mrays/s\s+median\s+([\d.]+)"
                     r".*cpu\s+(\d+)%.*hits (\d+) sum_t (\S+) sum_prim (\d+) hash ([0-9a-f]+)", line)
        if m and m.group(2) == SINGLE[m.group(1)]:
            rows[m.group(1)] = dict(rays=int(m.group(4)), best=float(m.group(5)), median=float(m.group(6)),
                                    cpu=int(m.group(7)), hits=int(m.group(8)), sum_t=float(m.group(9)),
                                    sum_prim=int(m.group(10)), hash=m.group(11))
        m = re.match(r"build medium threads=\d+\s+best\s+([\d.]+) ms.*bvh\s+([\d.]+) MiB", line)
        if m:
            build = dict(ms=float(m.group(1)), mib=float(m.group(2)))
    return rows, build


def prism_pass(path):
    rows = {}
    for line in open(path):
        o = json.loads(line)
        cpu = None if o.get("cpu_share") is None else round(100 * o["cpu_share"])
        rows[o["category"]] = dict(rays=o["rays"], hits=o["hits"], sum_t=o["sum_t"], sum_prim=o["sum_prim"],
                                   hash=o["hash"], best=o["mrays_best"], median=o["mrays_median"], cpu=cpu, json=o)
    return rows


def best_of(passes, cat):
    got = [p[cat] for p in passes if cat in p]
    return max(got, key=lambda r: r["best"]) if got else None


def diffs(path):
    out = {}
    if os.path.exists(path):
        for line in open(path):
            m = re.match(r"(\w+)\s*: (\d+) of \d+ pixels differ", line)
            if m:
                out[m.group(1)] = int(m.group(2))
    return out


def fmt_t(x):
    return "-" if x is None else f"{x:.10g}"


def main(out, meshes):
    print("| mesh | category | rays P / E | hits P / E | sum_t P / E | sum_prim P / E | hash P / E | pixels differing "
          "| best Mrays/s P / E (ratio) | median Mrays/s P / E (ratio) | cpu % P / E |")
    print("|---|---|---|---|---|---|---|---:|---|---|---|")
    builds = []
    for mesh in meshes:
        name = os.path.basename(mesh)
        ep = [embree_pass(f) for f in sorted(glob.glob(os.path.join(out, f"{name}.embree.*.txt")))]
        pp = [prism_pass(f) for f in sorted(glob.glob(os.path.join(out, f"{name}.prism.*.jsonl")))]
        d = diffs(os.path.join(out, f"{name}.compare.txt"))
        for cat in CATS:
            e, p = best_of([x[0] for x in ep], cat), best_of(pp, cat)
            if not e or not p:
                continue
            sum_t = "-" if cat == "shadow" else f"{fmt_t(p['sum_t'])} / {fmt_t(e['sum_t'])}"
            sum_prim = "-" if cat == "shadow" else f"{p['sum_prim']} / {e['sum_prim']}"
            same = "same" if p["hash"] == e["hash"] else "differ"
            print(f"| {name} | {cat} | {p['rays']} / {e['rays']} | {p['hits']} / {e['hits']} | {sum_t} | {sum_prim} "
                  f"| `{p['hash']}` / `{e['hash']}` ({same}) | {d.get(cat, '?')} "
                  f"| {p['best']:.2f} / {e['best']:.2f} ({p['best'] / e['best']:.2f}) "
                  f"| {p['median']:.2f} / {e['median']:.2f} ({p['median'] / e['median']:.2f}) "
                  f"| {p['cpu']} / {e['cpu']} |")
        eb = [x[1] for x in ep if x[1]]
        pj = [r["json"] for r in (pp[i]["primary"] for i in range(len(pp))) if r]
        if eb and pj:
            e = min(eb, key=lambda b: b["ms"])
            p = min(pj, key=lambda j: j["build_ms"])
            builds.append((name, p, e))
    print()
    print("| mesh | triangles | build ms P / E (ratio) | P BVH-only build ms | BVH bytes/triangle P / E "
          "| P whole mesh bytes/triangle |")
    print("|---|---:|---|---:|---|---:|")
    for name, p, e in builds:
        tris = p["triangles"]
        print(f"| {name} | {tris} | {p['build_ms']:.1f} / {e['ms']:.1f} ({p['build_ms'] / e['ms']:.2f}) "
              f"| {p['bvh_build_ms']:.1f} | {p['bvh_bytes'] / tris:.1f} / {e['mib'] * 1048576 / tris:.1f} "
              f"| {p['mesh_bytes'] / tris:.1f} |")
    print()
    for mesh in meshes:
        name = os.path.basename(mesh)
        path = os.path.join(out, f"{name}.rays.txt")
        if os.path.exists(path):
            lines = [" ".join(line.split()) for line in open(path) if line.strip()]
            print(f"- {name}, rays bit for bit against Embree's: " + "; ".join(lines))
        path = os.path.join(out, f"{name}.exact.txt")
        if os.path.exists(path):
            last = [line.strip() for line in open(path) if line.strip()][-1:]
            print(f"- {name}, exact closest hit of the differing primary pixels (ref = Embree, other = Prism): "
                  + " ".join(last))

if __name__ == "__main__":
    if len(sys.argv) < 3:
        print(__doc__)
        sys.exit(2)
    main(sys.argv[1], sys.argv[2:])
