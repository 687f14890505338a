"""Writes mitsuba_principled.txt: Mitsuba 3's own eval, pdf and sample of its
`principled` and `principledthin` BSDFs at random directions, which
crates/prism/tests/mitsuba_principled.rs compares with Prism's.

    pip install mitsuba && python3 mitsuba_principled.py > mitsuba_principled.txt

Lines: `C plugin name key=value...` gives a configuration (the parameters
passed to Mitsuba, colours as r,g,b), then `E name wo.xyz wi.xyz eval.rgb
pdf` and `S name wo.xyz u1 u2.xy wi.xyz weight.rgb pdf` for it, in Mitsuba's
local frame, with Prism's names: `wo` is Mitsuba's `si.wi` (towards the
viewer) and `wi` its sampled `bs.wo`.
"""
import math
import random

import mitsuba as mi

mi.set_variant('scalar_rgb')
random.seed(11)

RED = (0.7, 0.4, 0.2)
GREEN = (0.2, 0.8, 0.1)

CONFIGS = [
    ('principled', 'plain', {'base_color': RED}),
    ('principled', 'metal', {'base_color': RED, 'metallic': 0.7, 'roughness': 0.3, 'spec_tint': 0.4}),
    ('principled', 'sheen', {'base_color': GREEN, 'sheen': 0.8, 'sheen_tint': 0.5, 'roughness': 0.6,
                             'flatness': 0.5}),
    ('principled', 'clearcoat', {'base_color': RED, 'clearcoat': 0.9, 'clearcoat_gloss': 0.3, 'specular': 0.7,
                                 'roughness': 0.2}),
    ('principled', 'glass', {'base_color': GREEN, 'spec_trans': 0.6, 'roughness': 0.4, 'eta': 1.4}),
    ('principled', 'everything', {'base_color': RED, 'anisotropic': 0.7, 'roughness': 0.3, 'metallic': 0.3,
                                  'spec_trans': 0.3, 'clearcoat': 0.5, 'clearcoat_gloss': 0.6, 'sheen': 0.4,
                                  'sheen_tint': 0.3, 'spec_tint': 0.2, 'flatness': 0.3, 'specular': 0.4}),
    ('principled', 'scene1', {'base_color': GREEN, 'roughness': 0.15, 'anisotropic': 0.8, 'metallic': 0.1,
                              'clearcoat': 0.9, 'sheen': 0.2, 'specular': 0.7}),
    ('principled', 'rates', {'base_color': RED, 'spec_trans': 0.5, 'clearcoat': 0.5,
                             'main_specular_sampling_rate': 0.5, 'clearcoat_sampling_rate': 2.0,
                             'diffuse_reflectance_sampling_rate': 1.5}),
    ('principledthin', 'thin-plain', {'base_color': RED}),
    ('principledthin', 'thin-specular', {'base_color': RED, 'spec_trans': 0.7, 'roughness': 0.3, 'eta': 1.33,
                                         'spec_tint': 0.3}),
    ('principledthin', 'thin-diffuse', {'base_color': GREEN, 'diff_trans': 1.2, 'sheen': 0.5, 'sheen_tint': 0.5,
                                        'flatness': 0.4}),
    ('principledthin', 'thin-everything', {'base_color': (0.7, 0.1, 0.1), 'anisotropic': 0.8, 'spec_trans': 0.5,
                                           'diff_trans': 0.6, 'roughness': 0.25, 'eta': 1.33, 'sheen': 0.3}),
    ('principledthin', 'thin-rates', {'base_color': RED, 'spec_trans': 0.4, 'diff_trans': 0.8,
                                      'specular_reflectance_sampling_rate': 2.0,
                                      'specular_transmittance_sampling_rate': 0.5,
                                      'diffuse_reflectance_sampling_rate': 1.5,
                                      'diffuse_transmittance_sampling_rate': 0.7}),
]


def direction(upper):
    z = (0.02 + 0.98 * random.random()) * (1 if upper else -1)
    phi = 2 * math.pi * random.random()
    r = math.sqrt(1 - z * z)
    return (r * math.cos(phi), r * math.sin(phi), z)


def text(v):
    return ','.join('%.9g' % x for x in v) if isinstance(v, tuple) else '%.9g' % v


def main():
    print(f'# Mitsuba {mi.__version__}, scalar_rgb; written by mitsuba_principled.py')
    ctx = mi.BSDFContext()
    for plugin, name, params in CONFIGS:
        print('C', plugin, name, ' '.join(f'{k}={text(v)}' for k, v in params.items()))
        desc = {'type': plugin}
        for k, v in params.items():
            desc[k] = {'type': 'rgb', 'value': list(v)} if isinstance(v, tuple) else v
        bsdf = mi.load_dict(desc)
        for i in range(40):
            wo = direction(i % 4 != 3)
            wi = direction(i % 3 != 2)
            si = mi.SurfaceInteraction3f()
            si.wi = mi.Vector3f(*wo)
            si.sh_frame = mi.Frame3f(mi.Vector3f(1, 0, 0), mi.Vector3f(0, 1, 0), mi.Vector3f(0, 0, 1))
            si.n = mi.Vector3f(0, 0, 1)
            v = bsdf.eval(ctx, si, mi.Vector3f(*wi))
            p = bsdf.pdf(ctx, si, mi.Vector3f(*wi))
            nums = [*wo, *wi, v[0], v[1], v[2], p]
            print('E', name, ' '.join('%.9g' % x for x in nums))
            for _ in range(2):
                u1, u2 = random.random(), (random.random(), random.random())
                bs, w = bsdf.sample(ctx, si, u1, mi.Point2f(*u2))
                nums = [*wo, u1, *u2, bs.wo[0], bs.wo[1], bs.wo[2], w[0], w[1], w[2], bs.pdf]
                print('S', name, ' '.join('%.9g' % x for x in nums))


main()
