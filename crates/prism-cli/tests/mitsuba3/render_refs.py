"""Renders a scene NAME.xml here (`thinmix.xml`) with Mitsuba 3 (scalar_rgb) into
NAME.mitsuba.exr, its converged image, and NAME.mitsuba-var.exr, the variance
of one sample per pixel, as Mitsuba's own render tests make them: the scene's
`path` integrator inside Mitsuba's `moment` integrator, whose second moment
less the square of the first is the per-sample variance (in CIE XYZ; written
here as the linear sRGB values whose XYZ it is, since the z-test of
`prism_io::compare::ztest` converts the variance it reads from linear sRGB).

    pip install mitsuba && python3 render_refs.py thinmix 131072
"""
import sys

import mitsuba as mi
import numpy as np

mi.set_variant('scalar_rgb')

# Linear sRGB to XYZ, as Mitsuba and prism_io convert.
M = np.array([[0.412453, 0.357580, 0.180423], [0.212671, 0.715160, 0.072169], [0.019334, 0.119193, 0.950227]])


def main(name, spp):
    xml = open(f'{name}.xml').read()
    start = xml.index('<integrator type="path">')
    end = xml.index('</integrator>', start) + len('</integrator>')
    moment = '<integrator type="moment">' + xml[start:end] + '</integrator>'
    scene = mi.load_string(xml[:start] + moment + xml[end:], spp=spp)
    mi.render(scene, spp=spp, seed=1)
    b = np.array(scene.sensors()[0].film().bitmap(), dtype=np.float64)
    rgb, m1, m2 = b[..., 0:3], b[..., 3:6], b[..., 6:9]
    var_xyz = np.maximum(m2 - m1 * m1, 0.0)
    var_rgb = var_xyz @ np.linalg.inv(M).T
    mi.Bitmap(rgb.astype(np.float32)).write(f'{name}.mitsuba.exr')
    mi.Bitmap(var_rgb.astype(np.float32)).write(f'{name}.mitsuba-var.exr')
    print(f'{name}: {spp} spp, mean {rgb.mean((0, 1))}, mean variance (XYZ) {var_xyz.mean((0, 1))}')


main(sys.argv[1], int(sys.argv[2]))
