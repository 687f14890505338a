# Run inside Blender 3.4 (`blender -b --factory-startup --python THIS -- ARGS`), by
# bench/gltf_cycles.py: imports a glTF file with Blender's own importer, frames it with
# the camera the harness describes, lights it with a uniform world and a sun, renders
# with Cycles to a linear EXR and writes what it did (camera, bounds, times) as JSON.
#
#   ARGS: model.gltf out.exr out.json WIDTH HEIGHT SPP BOUNCES SKY SUN_DIR(x,y,z) SUN_E [VOLUME]
#   or:   --combine out.png a.exr b.exr   (a side-by-side PNG of two renders)
#
# SUN_DIR is the way the sunlight travels, in glTF's coordinates (y up); Blender's
# importer turns glTF (x, y, z) into Blender (x, -z, y), and so does this script.
#
# VOLUME is `spec` (the default) or `blender`. Blender's importer turns
# KHR_materials_volume's attenuation into a Volume Absorption node of colour c and
# density 1/d, whose absorption in Cycles is (1 - c)/d; the specification's is
# -ln(c)/d. With `spec` the node is set to absorb as the specification says (exactly,
# per channel: density max(-ln c)/d, colour 1 - (-ln c / d)/density), so the two
# renderers are compared on the same physics; `blender` keeps the importer's node.
import json
import math
import sys
import time

import numpy

# Blender 3.4's glTF importer uses aliases that numpy 1.24 removed.
for name, value in (("float", float), ("int", int), ("bool", bool), ("object", object)):
    if not hasattr(numpy, name):
        setattr(numpy, name, value)

import bpy  # noqa: E402
from mathutils import Vector  # noqa: E402

args = sys.argv[sys.argv.index("--") + 1:]


def combine(paths, out_png, gap=4):
    """Side by side, sRGB-encoded, clipped: the PNG a reader compares by eye."""
    images = [bpy.data.images.load(p) for p in paths]
    w, h = images[0].size
    rows = []
    for im in images:
        px = numpy.array(im.pixels[:], dtype=numpy.float64).reshape(h, w, 4)[:, :, :3].clip(0.0, 1.0)
        srgb = numpy.where(px <= 0.0031308, 12.92 * px, 1.055 * px ** (1 / 2.4) - 0.055)
        rows.append(srgb)
        rows.append(numpy.ones((h, gap, 3)))
    rgb = numpy.concatenate(rows[:-1], axis=1)
    out = bpy.data.images.new("side", rgb.shape[1], h, alpha=False, float_buffer=False)
    rgba = numpy.concatenate([rgb, numpy.ones((h, rgb.shape[1], 1))], axis=2)
    out.pixels[:] = rgba.ravel().tolist()
    out.filepath_raw = out_png
    out.file_format = "PNG"
    out.save()


if args[0] == "--combine":
    combine(args[2:], args[1])
    sys.exit(0)

model, out_exr, out_json = args[0], args[1], args[2]
width, height, spp, bounces = (int(a) for a in args[3:7])
sky = float(args[7])
sun_dir_gltf = [float(x) for x in args[8].split(",")]
sun_e = float(args[9])
volume_mode = args[10] if len(args) > 10 else "spec"


def to_blender(v):
    return Vector((v[0], -v[2], v[1]))


def to_gltf(v):
    return [v[0], v[2], -v[1]]


bpy.ops.wm.read_factory_settings(use_empty=True)
scene = bpy.context.scene
t0 = time.perf_counter()
bpy.ops.import_scene.gltf(filepath=model)
import_s = time.perf_counter() - t0


def gltf_json(path):
    """The glTF document of a .gltf or .glb file."""
    data = open(path, "rb").read()
    if data[:4] == b"glTF":
        length = int.from_bytes(data[12:16], "little")
        return json.loads(data[20:20 + length])
    return json.loads(data)


def spec_volumes(doc):
    """Re-sets each imported Volume Absorption to the specification's -ln(c)/d."""
    for m in doc.get("materials", []):
        v = m.get("extensions", {}).get("KHR_materials_volume")
        if not v or v.get("thicknessFactor", 0) == 0 or "attenuationDistance" not in v:
            continue
        mat = bpy.data.materials.get(m.get("name", ""))
        nodes = [n for n in mat.node_tree.nodes if n.type == "VOLUME_ABSORPTION"] if mat else []
        sigma = [-math.log(max(c, 1e-12)) / v["attenuationDistance"] for c in v.get("attenuationColor", [1, 1, 1])]
        density = max(sigma)
        for n in nodes:
            if density > 0:
                n.inputs["Color"].default_value = [1 - s_ / density for s_ in sigma] + [1.0]
                n.inputs["Density"].default_value = density


if volume_mode == "spec":
    spec_volumes(gltf_json(model))

# Bounds of every mesh in world space (Blender's coordinates).
lo = Vector((math.inf,) * 3)
hi = Vector((-math.inf,) * 3)
triangles = 0
depsgraph = bpy.context.evaluated_depsgraph_get()
for ob in scene.objects:
    if ob.type != "MESH":
        continue
    for corner in ob.bound_box:
        p = ob.matrix_world @ Vector(corner)
        lo = Vector(map(min, lo, p))
        hi = Vector(map(max, hi, p))
    mesh = ob.evaluated_get(depsgraph).to_mesh()
    mesh.calc_loop_triangles()
    triangles += len(mesh.loop_triangles)
    ob.evaluated_get(depsgraph).to_mesh_clear()

# The camera: looking at the bounds' centre from the front-right, above (glTF axes),
# far enough that the bounding sphere fills the vertical field of view.
fov = 40.0
lo_g, hi_g = to_gltf(lo), to_gltf(hi)
lo_g, hi_g = [min(a, b) for a, b in zip(lo_g, hi_g)], [max(a, b) for a, b in zip(lo_g, hi_g)]
centre = [(a + b) / 2 for a, b in zip(lo_g, hi_g)]
radius = max(1e-6, 0.5 * math.dist(lo_g, hi_g))
distance = radius / math.sin(math.radians(fov) / 2) * 1.05
az, el = math.radians(35.0), math.radians(25.0)
view = [math.cos(el) * math.sin(az), math.sin(el), math.cos(el) * math.cos(az)]
eye = [c + distance * v for c, v in zip(centre, view)]

cam_data = bpy.data.cameras.new("harness")
cam_data.sensor_fit = "VERTICAL"
cam_data.angle_y = math.radians(fov)
cam_data.clip_start = distance * 1e-3
cam_data.clip_end = distance * 1e3
cam = bpy.data.objects.new("harness", cam_data)
scene.collection.objects.link(cam)
cam.location = to_blender(eye)
forward = to_blender(centre) - to_blender(eye)
cam.rotation_euler = forward.to_track_quat("-Z", "Y").to_euler()
scene.camera = cam

# A uniform sky and a sun (an ideal one: angle 0, as Prism's directional light).
world = bpy.data.worlds.new("harness")
world.use_nodes = True
bg = world.node_tree.nodes["Background"]
bg.inputs[0].default_value = (sky, sky, sky, 1.0)
bg.inputs[1].default_value = 1.0
scene.world = world
for ob in list(scene.objects):
    if ob.type == "LIGHT":  # the file's own lights stay out of the comparison
        bpy.data.objects.remove(ob)
sun_data = bpy.data.lights.new("sun", "SUN")
sun_data.energy = sun_e
sun_data.angle = 0.0
sun = bpy.data.objects.new("sun", sun_data)
scene.collection.objects.link(sun)
sun.rotation_euler = to_blender(sun_dir_gltf).to_track_quat("-Z", "Y").to_euler()

# Cycles, converged and unbiased: no clamping, no caustic blur, no denoiser, a box filter
# of one pixel (Prism's), every bounce kind up to BOUNCES, linear output.
scene.render.engine = "CYCLES"
cy = scene.cycles
cy.device = "CPU"
cy.samples = spp
cy.use_adaptive_sampling = False
cy.use_denoising = False
cy.max_bounces = bounces
cy.diffuse_bounces = bounces
cy.glossy_bounces = bounces
cy.transmission_bounces = bounces
cy.transparent_max_bounces = bounces
cy.volume_bounces = 0
cy.sample_clamp_direct = 0.0
cy.sample_clamp_indirect = 0.0
cy.blur_glossy = 0.0
cy.caustics_reflective = True
cy.caustics_refractive = True
cy.pixel_filter_type = "BOX"
cy.filter_width = 1.0
cy.seed = 0
scene.render.film_transparent = False
scene.render.resolution_x = width
scene.render.resolution_y = height
scene.render.resolution_percentage = 100
scene.render.threads_mode = "AUTO"
scene.view_settings.view_transform = "Standard"
scene.view_settings.look = "None"
scene.view_settings.exposure = 0.0
scene.view_settings.gamma = 1.0
scene.render.image_settings.file_format = "OPEN_EXR"
scene.render.image_settings.color_depth = "32"
scene.render.image_settings.exr_codec = "ZIP"
scene.render.filepath = out_exr

t0 = time.perf_counter()
bpy.ops.render.render(write_still=True)
render_s = time.perf_counter() - t0

with open(out_json, "w") as f:
    json.dump(
        {
            "eye": eye,
            "look_at": centre,
            "up": [0.0, 1.0, 0.0],
            "fov": fov,
            "bounds": [lo_g, hi_g],
            "triangles": triangles,
            "import_s": import_s,
            "render_s": render_s,
        },
        f,
    )
