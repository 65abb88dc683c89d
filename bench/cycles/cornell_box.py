# Renders Kousen's Cornell box (scenes/models/cornell_box_path.obj/.mtl, the camera of
# scenes/cornell-box-path.json) with Blender Cycles on the CPU, for bench/cycles_compare.sh.
#   blender -b --factory-startup -P cornell_box.py -- OBJ SPP SEED MAX_BOUNCES OUT.exr
# Same geometry, Lambertian reflectances and emitted radiance as Kousen's scene; box pixel
# filter of one pixel, no denoising, no adaptive sampling, no clamping, no light threshold,
# emission from the light's front side only (Kousen's default). Prints one JSON line with the
# time of the render call (scene sync, BVH build and sampling).
import json
import math
import sys
import time

import bpy
from mathutils import Matrix, Vector

obj_path, spp, seed, bounces, out = sys.argv[sys.argv.index("--") + 1:]
spp, seed, bounces = int(spp), int(seed), int(bounces)

bpy.ops.wm.read_factory_settings(use_empty=True)
scene = bpy.context.scene

# Kousen's coordinates as they are: the importer's identity axes (y stays up).
bpy.ops.wm.obj_import(filepath=obj_path, forward_axis="Y", up_axis="Z")

# Materials from the MTL file, rebuilt as Cycles node trees: Kd a Lambertian, Ke radiance.
mtl = {}
with open(obj_path[:-4] + ".mtl") as f:
    name = None
    for line in f:
        parts = line.split()
        if not parts or parts[0].startswith("#"):
            continue
        if parts[0] == "newmtl":
            name = parts[1]
            mtl[name] = {}
        elif parts[0] in ("Kd", "Ke"):
            mtl[name][parts[0]] = [float(v) for v in parts[1:4]]

for material in bpy.data.materials:
    key = material.name.split(".")[0]
    if key not in mtl:
        continue
    material.use_nodes = True
    nodes, links = material.node_tree.nodes, material.node_tree.links
    nodes.clear()
    output = nodes.new("ShaderNodeOutputMaterial")
    diffuse = nodes.new("ShaderNodeBsdfDiffuse")
    diffuse.inputs["Color"].default_value = (*mtl[key]["Kd"], 1)
    diffuse.inputs["Roughness"].default_value = 0
    surface = diffuse.outputs["BSDF"]
    if "Ke" in mtl[key]:
        emission = nodes.new("ShaderNodeEmission")
        emission.inputs["Color"].default_value = (*mtl[key]["Ke"], 1)
        emission.inputs["Strength"].default_value = 1
        add = nodes.new("ShaderNodeAddShader")
        links.new(diffuse.outputs["BSDF"], add.inputs[0])
        links.new(emission.outputs["Emission"], add.inputs[1])
        # Emit from the front side only: the back face is the diffuse part alone.
        geometry = nodes.new("ShaderNodeNewGeometry")
        mix = nodes.new("ShaderNodeMixShader")
        links.new(geometry.outputs["Backfacing"], mix.inputs["Fac"])
        links.new(add.outputs["Shader"], mix.inputs[1])
        links.new(diffuse.outputs["BSDF"], mix.inputs[2])
        surface = mix.outputs["Shader"]
    links.new(surface, output.inputs["Surface"])

world = bpy.data.worlds.new("black")
world.use_nodes = True
world.node_tree.nodes["Background"].inputs["Strength"].default_value = 0
scene.world = world

# The lecture's camera frame: z' = -V/|V|, x' = U×z'/|U×z'|, y' = z'×x' (Blender's camera also
# looks down its -z with y up).
eye, look_at, up = Vector((278, 273, -800)), Vector((278, 273, 0)), Vector((0, 1, 0))
z = (eye - look_at).normalized()
x = up.cross(z).normalized()
y = z.cross(x)
camera_data = bpy.data.cameras.new("camera")
camera_data.sensor_fit = "VERTICAL"
camera_data.angle = math.radians(39.3)
camera_data.clip_start, camera_data.clip_end = 1, 1e5
camera = bpy.data.objects.new("camera", camera_data)
camera.matrix_world = Matrix(((x[0], y[0], z[0], eye[0]), (x[1], y[1], z[1], eye[1]),
                              (x[2], y[2], z[2], eye[2]), (0, 0, 0, 1)))
scene.collection.objects.link(camera)
scene.camera = camera

scene.render.engine = "CYCLES"
cycles = scene.cycles
cycles.device = "CPU"
cycles.samples = spp
cycles.seed = seed
cycles.use_adaptive_sampling = False
cycles.use_denoising = False
cycles.pixel_filter_type = "BOX"
cycles.filter_width = 1.0
cycles.max_bounces = cycles.diffuse_bounces = bounces
cycles.glossy_bounces = cycles.transmission_bounces = cycles.transparent_max_bounces = bounces
cycles.volume_bounces = 0
cycles.sample_clamp_direct = cycles.sample_clamp_indirect = 0
cycles.light_sampling_threshold = 0
scene.render.resolution_x = scene.render.resolution_y = 512
scene.render.resolution_percentage = 100
scene.render.threads_mode = "FIXED"
scene.render.threads = 2
scene.render.image_settings.file_format = "OPEN_EXR"
scene.render.image_settings.color_depth = "32"
scene.render.image_settings.color_mode = "RGB"
scene.render.filepath = out
scene.view_settings.view_transform = "Standard"

start = time.perf_counter()
bpy.ops.render.render(write_still=True)
seconds = time.perf_counter() - start
print(json.dumps({"renderer": "cycles", "spp": spp, "seed": seed, "render_s": round(seconds, 3),
                  "output": out}))
