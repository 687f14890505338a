#!/usr/bin/env python3
"""compare_rays.py REF_PREFIX OTHER_PREFIX

Bitwise comparison of the rays two tracers generated (RAYS.md section 7,
`_rays_{primary,shadow,bounce}.ray`: 8 f32 per pixel, NaN where a pixel has no
ray), e.g. REF_PREFIX = DIR/dragon_vrip.ply_medium written by
`embree_bench MESH --dump DIR --dump-rays` and OTHER_PREFIX = DIR/dragon_vrip.ply_prism
written by `prism bench rays MESH --dump DIR --dump-rays`.

Primary rays must match on every pixel. Secondary rays are a function of the
primary primID, so they are compared on the pixels where both tracers' primary
primIDs agree (`_primary_prim.u32`); pixels where they differ are ties that
compare_dumps.py reports. Exit status 0 when every compared ray matches.
Standard library only.
"""
import sys
from array import array

REC = 32  # bytes per ray record


def load(path):
    with open(path, "rb") as f:
        return f.read()


def main(ref, other):
    rp, op = array("I"), array("I")
    rp.frombytes(load(ref + "_primary_prim.u32"))
    op.frombytes(load(other + "_primary_prim.u32"))
    same = [a == b for a, b in zip(rp, op)]
    bad_total = 0
    for cat in ("primary", "shadow", "bounce"):
        r, o = load(ref + f"_rays_{cat}.ray"), load(other + f"_rays_{cat}.ray")
        assert len(r) == len(o) == REC * len(rp), f"{cat}: different sizes"
        compared = bad = 0
        for i in range(len(rp)):
            if cat != "primary" and not same[i]:
                continue
            compared += 1
            if r[REC * i:REC * i + REC] != o[REC * i:REC * i + REC]:
                bad += 1
        skipped = len(rp) - compared
        print(f"{cat:8s}: {bad} of {compared} pixels differ bitwise"
              + (f" ({skipped} pixels with a different primary primID not compared)" if skipped else ""))
        bad_total += bad
    return 0 if bad_total == 0 else 1


if __name__ == "__main__":
    if len(sys.argv) != 3:
        print(__doc__)
        sys.exit(2)
    sys.exit(main(sys.argv[1], sys.argv[2]))
