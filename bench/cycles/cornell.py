"""The Cornell box in Blender's Cycles, as the peer of scenes/cornell.yaml.

    blender -b --factory-startup -P bench/cycles/cornell.py -- MESH_DIR OUT.exr \
        SIZE SAMPLES BOUNCES THREADS SEED

MESH_DIR holds Cornell's cbox_*.obj in millimetres (mitsuba-data's scenes/cbox/meshes).
The scene is built here from those files with the materials of scripts/make-cornell.py
(read from scenes/cornell.yaml's first lines would tie the two; the values are repeated
below and checked by bench/cornell.sh against the YAML): Lambertian surfaces, the
luminaire an emitter of the same radiance, a pinhole camera of 39.3077 degrees, a box
pixel filter, `BOUNCES` bounces (snell's max_depth), no clamping, no denoising, no
adaptive sampling, linear EXR out. Blender is z-up: snell's (x, y, z) is (x, -z, y).
"""
import os
import sys
import time

import bpy
from mathutils import Vector

argv = sys.argv[sys.argv.index("--") + 1:]
mesh_dir, out = argv[0], argv[1]
size, samples, bounces, threads, seed = (int(a) for a in argv[2:7])

MATERIALS = {
    "white": (0.738, 0.7362, 0.7351),
    "red": (0.4722, 0.0472, 0.0488),
    "green": (0.0879, 0.3983, 0.0845),
}
LIGHT = (17.199, 11.4715, 3.0445)
PARTS = [("floor", "white"), ("ceiling", "white"), ("back", "white"),
         ("greenwall", "green"), ("redwall", "red"), ("smallbox", "white"),
         ("largebox", "white"), ("luminaire", "light")]


def to_blender(v):
    x, y, z = v
    return (x, -z, y)


def read_obj(path):
    verts, faces = [], []
    for line in open(path):
        f = line.split()
        if f and f[0] == "v":
            verts.append(tuple(float(x) for x in f[1:4]))
        elif f and f[0] == "f":
            faces.append([int(x.split("/")[0]) - 1 for x in f[1:]])
    return verts, faces


def material(name):
    m = bpy.data.materials.new(name)
    m.use_nodes = True
    nt = m.node_tree
    nt.nodes.clear()
    outn = nt.nodes.new("ShaderNodeOutputMaterial")
    if name == "light":
        # Emission plus the luminaire's own diffuse reflectance (0.78, as the data). The
        # emission is one-sided, as in snell and Mitsuba (Cycles' is two-sided unless told:
        # its back would light the ceiling through the 0.5 mm gap, a bright rim).
        em = nt.nodes.new("ShaderNodeEmission")
        em.inputs["Color"].default_value = (*LIGHT, 1)
        geo = nt.nodes.new("ShaderNodeNewGeometry")
        inv = nt.nodes.new("ShaderNodeMath")
        inv.operation = "SUBTRACT"
        inv.inputs[0].default_value = 1.0
        nt.links.new(geo.outputs["Backfacing"], inv.inputs[1])
        nt.links.new(inv.outputs[0], em.inputs["Strength"])
        d = nt.nodes.new("ShaderNodeBsdfDiffuse")
        d.inputs["Color"].default_value = (0.78, 0.78, 0.78, 1)
        d.inputs["Roughness"].default_value = 0.0
        add = nt.nodes.new("ShaderNodeAddShader")
        nt.links.new(em.outputs[0], add.inputs[0])
        nt.links.new(d.outputs[0], add.inputs[1])
        nt.links.new(add.outputs[0], outn.inputs["Surface"])
    else:
        d = nt.nodes.new("ShaderNodeBsdfDiffuse")
        d.inputs["Color"].default_value = (*MATERIALS[name], 1)
        d.inputs["Roughness"].default_value = 0.0  # Lambertian
        nt.links.new(d.outputs[0], outn.inputs["Surface"])
    return m


bpy.ops.wm.read_factory_settings(use_empty=True)
scene = bpy.context.scene
mats = {n: material(n) for n in list(MATERIALS) + ["light"]}
for part, mat in PARTS:
    verts, faces = read_obj(os.path.join(mesh_dir, "cbox_%s.obj" % part))
    if part == "luminaire":
        verts = [(x, y - 0.5, z) for x, y, z in verts]
    mesh = bpy.data.meshes.new(part)
    mesh.from_pydata([to_blender(v) for v in verts], [], faces)
    mesh.update()
    obj = bpy.data.objects.new(part, mesh)
    obj.data.materials.append(mats[mat])
    scene.collection.objects.link(obj)

cam_data = bpy.data.cameras.new("camera")
cam_data.sensor_fit = "HORIZONTAL"
cam_data.clip_start = 0.01
cam_data.clip_end = 1e6  # the box is 1.4 m (1400 units) away
cam_data.angle = 39.3077 * 3.141592653589793 / 180
cam = bpy.data.objects.new("camera", cam_data)
cam.location = Vector(to_blender((278, 273, -800)))
direction = Vector(to_blender((278, 273, 0))) - cam.location
cam.rotation_euler = direction.to_track_quat("-Z", "Y").to_euler()
scene.collection.objects.link(cam)
scene.camera = cam

world = bpy.data.worlds.new("black")
world.use_nodes = True
world.node_tree.nodes["Background"].inputs["Strength"].default_value = 0
scene.world = world

scene.render.engine = "CYCLES"
c = scene.cycles
c.device = "CPU"
c.samples = samples
c.use_adaptive_sampling = False
c.use_denoising = False
c.max_bounces = bounces
c.diffuse_bounces = bounces
c.glossy_bounces = bounces
c.transmission_bounces = bounces
c.transparent_max_bounces = bounces
c.min_light_bounces = 0
c.sample_clamp_direct = 0
c.sample_clamp_indirect = 0
c.caustics_reflective = True
c.caustics_refractive = True
c.blur_glossy = 0
c.pixel_filter_type = "BOX"
c.filter_width = 1.0
c.seed = seed
scene.render.resolution_x = size
scene.render.resolution_y = size
scene.render.resolution_percentage = 100
scene.render.threads_mode = "FIXED"
scene.render.threads = threads
scene.render.use_persistent_data = False
scene.view_settings.view_transform = "Standard"
scene.view_settings.look = "None"
scene.view_settings.exposure = 0
scene.view_settings.gamma = 1
scene.render.image_settings.file_format = "OPEN_EXR"
scene.render.image_settings.color_depth = "32"
scene.render.image_settings.color_mode = "RGB"
scene.render.filepath = out
start = time.time()
bpy.ops.render.render(write_still=True)
print("cycles: rendered %dx%d at %d spp in %.3f s (including scene sync)" %
      (size, size, samples, time.time() - start))
