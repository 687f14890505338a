"""Writes mitsuba_bsdfs.txt: Mitsuba 3's own eval, pdf and sample of its rough
BSDFs (both microfacet distributions) and smooth plastic at random directions,
which crates/prism/tests/mitsuba_bsdfs.rs compares with Prism's.

    pip install mitsuba && python3 mitsuba_bsdfs.py > mitsuba_bsdfs.txt

Lines: `E name wo.xyz wi.xyz eval.rgb pdf` and `S name wo.xyz u1 u2.xy wi.xyz
weight.rgb pdf`, in Mitsuba's local frame, with Prism's names: `wo` is
Mitsuba's `si.wi` (towards the viewer) and `wi` its sampled `bs.wo`. `name`
is one of the configurations below, which the test builds again.
"""
import math
import random

import mitsuba as mi

mi.set_variant('scalar_rgb')
random.seed(7)

GOLD_ETA = [0.143119, 0.374957, 1.442479]
GOLD_K = [3.9831604, 2.3857207, 1.6032153]
RED = {'type': 'rgb', 'value': [0.7, 0.4, 0.2]}
TINT = {'type': 'rgb', 'value': [1.0, 0.5, 0.25]}


def configs():
    for d in ['ggx', 'beckmann']:
        for a in [0.05, 0.3, 0.7]:
            yield f'conductor-{d}-{a}', {'type': 'roughconductor', 'distribution': d, 'alpha': a,
                                         'eta': {'type': 'rgb', 'value': GOLD_ETA},
                                         'k': {'type': 'rgb', 'value': GOLD_K}}
            yield f'dielectric-{d}-{a}', {'type': 'roughdielectric', 'distribution': d, 'alpha': a,
                                          'int_ior': 1.5, 'ext_ior': 1.0}
            yield f'plastic-{d}-{a}', {'type': 'roughplastic', 'distribution': d, 'alpha': a,
                                       'int_ior': 1.49, 'ext_ior': 1.0, 'diffuse_reflectance': RED}
        yield f'plastic-{d}-0.2-nonlinear', {'type': 'roughplastic', 'distribution': d, 'alpha': 0.2,
                                             'int_ior': 1.49, 'ext_ior': 1.0, 'nonlinear': True,
                                             'diffuse_reflectance': RED}
        yield f'plastic-{d}-0.2-tinted', {'type': 'roughplastic', 'distribution': d, 'alpha': 0.2,
                                          'int_ior': 1.6, 'ext_ior': 1.2, 'diffuse_reflectance': RED,
                                          'specular_reflectance': TINT}
    yield 'smoothplastic', {'type': 'plastic', 'int_ior': 1.49, 'ext_ior': 1.0, 'diffuse_reflectance': RED}


def direction(upper):
    z = (0.02 + 0.98 * random.random()) * (1 if upper else -1)
    phi = 2 * math.pi * random.random()
    r = math.sqrt(1 - z * z)
    return (r * math.cos(phi), r * math.sin(phi), z)


def main():
    print(f'# Mitsuba {mi.__version__}, scalar_rgb; written by mitsuba_bsdfs.py')
    ctx = mi.BSDFContext()
    for name, desc in configs():
        bsdf = mi.load_dict(desc)
        two_sided = name.startswith('dielectric')
        for i in range(24):
            wo = direction(not two_sided or i % 2 == 0)
            wi = direction(not two_sided or i % 3 != 0)
            si = mi.SurfaceInteraction3f()
            si.wi = mi.Vector3f(*wo)
            si.sh_frame = mi.Frame3f(mi.Vector3f(0, 0, 1))
            si.n = mi.Vector3f(0, 0, 1)
            v = bsdf.eval(ctx, si, mi.Vector3f(*wi))
            p = bsdf.pdf(ctx, si, mi.Vector3f(*wi))
            nums = [*wo, *wi, v[0], v[1], v[2], p]
            print('E', name, ' '.join('%.9g' % x for x in nums))
            u1, u2 = random.random(), (random.random(), random.random())
            bs, w = bsdf.sample(ctx, si, u1, mi.Point2f(*u2))
            nums = [*wo, u1, *u2, bs.wo[0], bs.wo[1], bs.wo[2], w[0], w[1], w[2], bs.pdf]
            print('S', name, ' '.join('%.9g' % x for x in nums))


main()
