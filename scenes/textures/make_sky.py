#!/usr/bin/env python3
"""Writes sky.hdr, the procedural environment map of scenes/materials.toml: a
latitude-longitude (equirectangular) Radiance HDR image, 256x128, in Prism's and
Mitsuba's convention (top row = +y, left edge = -z, a quarter across = +x).

A blue-to-white sky gradient, a darker ground below the horizon and a small
bright sun (angular radius 4 degrees) at 35 degrees elevation. Run it from
anywhere; it writes next to itself. Standard library only."""
import math, os, struct

W, H = 256, 128
SUN_ELEV, SUN_AZIM, SUN_RADIUS = math.radians(35), math.radians(60), math.radians(4.0)
sun = (math.cos(SUN_ELEV) * math.sin(SUN_AZIM), math.sin(SUN_ELEV), -math.cos(SUN_ELEV) * math.cos(SUN_AZIM))

def radiance(d):
    x, y, z = d
    cos_sun = x * sun[0] + y * sun[1] + z * sun[2]
    if cos_sun > math.cos(SUN_RADIUS):
        return (150.0, 140.0, 120.0)
    if y < 0:
        g = 0.18 + 0.05 * math.exp(8 * y)
        return (g * 1.1, g, g * 0.85)
    t = y ** 0.5
    sky = tuple((1 - t) * h + t * z_ for h, z_ in zip((1.0, 1.0, 1.05), (0.25, 0.45, 1.1)))
    glow = 0.6 * max(cos_sun, 0.0) ** 32
    return tuple(c + glow * w for c, w in zip(sky, (1.0, 0.9, 0.7)))

def rgbe(c):
    m = max(c)
    if m < 1e-32:
        return b"\0\0\0\0"
    e = math.frexp(m)[1]
    s = 256.0 / 2.0 ** e
    return bytes([min(255, int(c[0] * s)), min(255, int(c[1] * s)), min(255, int(c[2] * s)), e + 128])

out = bytearray(b"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y %d +X %d\n" % (H, W))
for j in range(H):
    theta = math.pi * (j + 0.5) / H
    for i in range(W):
        phi = 2 * math.pi * (i + 0.5) / W
        d = (math.sin(theta) * math.sin(phi), math.cos(theta), -math.sin(theta) * math.cos(phi))
        out += rgbe(radiance(d))
with open(os.path.join(os.path.dirname(os.path.abspath(__file__)), "sky.hdr"), "wb") as f:
    f.write(out)
