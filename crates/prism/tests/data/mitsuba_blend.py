"""Writes mitsuba_blend.txt: Mitsuba 3's own eval, pdf and sample of
`thindielectric` and of `blendbsdf` over pairs of BSDFs (smooth, rough,
two-sided, delta and nested), at random directions, which
crates/prism/tests/mitsuba_blend.rs compares with Prism's surfaces.

    pip install mitsuba && python3 mitsuba_blend.py > mitsuba_blend.txt

Lines as mitsuba_bsdfs.py's: `E name wo.xyz wi.xyz eval.rgb pdf` and
`S name wo.xyz u1 u2.xy wi.xyz weight.rgb pdf delta`, in Mitsuba's local
frame with Prism's names (`wo` towards the viewer, `wi` the sampled
direction). `name` is one of the configurations below, which the test builds
again. Rough children use Beckmann, whose samples Prism draws as Mitsuba does.
"""
import math
import random

import mitsuba as mi

mi.set_variant('scalar_rgb')
random.seed(11)

GOLD_ETA = [0.143119, 0.374957, 1.442479]
GOLD_K = [3.9831604, 2.3857207, 1.6032153]
RED = {'type': 'rgb', 'value': [0.7, 0.4, 0.2]}

DIFFUSE = {'type': 'diffuse', 'reflectance': RED}
ROUGH_GOLD = {'type': 'roughconductor', 'distribution': 'beckmann', 'alpha': 0.3,
              'eta': {'type': 'rgb', 'value': GOLD_ETA}, 'k': {'type': 'rgb', 'value': GOLD_K}}
GOLD = {'type': 'conductor', 'eta': {'type': 'rgb', 'value': GOLD_ETA}, 'k': {'type': 'rgb', 'value': GOLD_K}}
THIN = {'type': 'thindielectric', 'int_ior': 1.7, 'ext_ior': 1.1,
        'specular_reflectance': {'type': 'rgb', 'value': [0.9, 0.8, 0.7]},
        'specular_transmittance': {'type': 'rgb', 'value': [0.5, 0.6, 0.4]}}
ROUGH_GLASS = {'type': 'roughdielectric', 'distribution': 'beckmann', 'alpha': 0.2, 'int_ior': 1.5, 'ext_ior': 1.0}
PLASTIC = {'type': 'plastic', 'int_ior': 1.49, 'ext_ior': 1.0, 'diffuse_reflectance': RED}


def blend(w, a, b):
    return {'type': 'blendbsdf', 'weight': w, 'a': a, 'b': b}


# (name, BSDF, seen from below too)
CONFIGS = [
    ('thin', THIN, True),
    ('diffuse+roughgold', blend(0.3, DIFFUSE, ROUGH_GOLD), False),
    ('diffuse+gold', blend(0.6, DIFFUSE, GOLD), False),
    ('thin+diffuse', blend(0.4, THIN, DIFFUSE), True),
    ('twosided+roughglass', blend(0.5, {'type': 'twosided', 'bsdf': DIFFUSE}, ROUGH_GLASS), True),
    ('plastic+blend', blend(0.7, PLASTIC, blend(0.3, DIFFUSE, ROUGH_GOLD)), False),
]


def direction(upper):
    z = (0.02 + 0.98 * random.random()) * (1 if upper else -1)
    phi = 2 * math.pi * random.random()
    r = math.sqrt(1 - z * z)
    return (r * math.cos(phi), r * math.sin(phi), z)


def main():
    print(f'# Mitsuba {mi.__version__}, scalar_rgb; written by mitsuba_blend.py')
    ctx = mi.BSDFContext()
    for name, desc, below in CONFIGS:
        bsdf = mi.load_dict(desc)
        for i in range(40):
            wo = direction(not below or i % 2 == 0)
            wi = direction(not below or i % 3 != 0)
            si = mi.SurfaceInteraction3f()
            si.wi = mi.Vector3f(*wo)
            si.sh_frame = mi.Frame3f(mi.Vector3f(0, 0, 1))
            si.n = mi.Vector3f(0, 0, 1)
            v = bsdf.eval(ctx, si, mi.Vector3f(*wi))
            p = bsdf.pdf(ctx, si, mi.Vector3f(*wi))
            print('E', name, ' '.join('%.9g' % x for x in [*wo, *wi, v[0], v[1], v[2], p]))
            for _ in range(2):
                u1, u2 = random.random(), (random.random(), random.random())
                bs, w = bsdf.sample(ctx, si, u1, mi.Point2f(*u2))
                delta = 1 if mi.has_flag(bs.sampled_type, mi.BSDFFlags.Delta) else 0
                nums = [*wo, u1, *u2, bs.wo[0], bs.wo[1], bs.wo[2], w[0], w[1], w[2], bs.pdf, delta]
                print('S', name, ' '.join('%.9g' % x for x in nums))


main()
