# Builds a Kousen JSON scene in Blender and renders it with Cycles on the CPU, for
# bench/cycles_scene.sh:
#   blender -b --factory-startup -P kousen_scene.py -- SCENE.json SPP SEED OUT.exr
# The subset of the scene format the benchmark scenes use: a camera by look_at or view with fov
# or a screen window; image size; the path tracer's max_depth (Cycles' bounces are one fewer:
# it does not count the first hit); meshes from OBJ files (with transform lists) or written
# inline, spheres (tessellated finely: emissive ones are then mesh lights, which Cycles samples
# as Kousen samples its emitters), planes (a square of 400 units a side) and an equirectangular
# environment (Kousen's layout: +y up, the image's centre looking along -z). Materials:
# Lambertian (Diffuse BSDF), emission from the front side (Emission), and conductors
# (Principled BSDF, metallic, GGX, roughness sqrt(alpha), base colour the conductor's
# reflectance at normal incidence from eta and k: Cycles 3.4 has no complex-index Fresnel, so
# its metals' Fresnel follows Schlick's curve from that colour rather than the exact one).
# Box pixel filter of one pixel, no denoising, no adaptive sampling, no clamping, no light
# threshold, 2 threads. Prints one JSON line with the time of the render call (scene sync, BVH
# build and sampling).
import json
import math
import os
import sys
import time

import bpy
from mathutils import Matrix, Vector

scene_path, spp, seed, out = sys.argv[sys.argv.index("--") + 1:]
spp, seed = int(spp), int(seed)
desc = json.load(open(scene_path))
base = os.path.dirname(os.path.abspath(scene_path))

bpy.ops.wm.read_factory_settings(use_empty=True)
scene = bpy.context.scene


def colour(v):
    return [float(v)] * 3 if not isinstance(v, list) else [float(c) for c in v]


def normal_reflectance(eta, k):  # |(eta + ik - 1) / (eta + ik + 1)|^2
    return [((n - 1) ** 2 + kk * kk) / ((n + 1) ** 2 + kk * kk) for n, kk in zip(eta, k)]


def material(spec, name):
    if isinstance(spec, str):
        spec = desc["materials"][spec]
    m = bpy.data.materials.new(name)
    m.use_nodes = True
    nodes, links = m.node_tree.nodes, m.node_tree.links
    nodes.clear()
    output = nodes.new("ShaderNodeOutputMaterial")
    if "eta" in spec:
        bsdf = nodes.new("ShaderNodeBsdfPrincipled")
        bsdf.distribution = "GGX"
        bsdf.inputs["Base Color"].default_value = (*normal_reflectance(colour(spec["eta"]),
                                                                       colour(spec["k"])), 1)
        bsdf.inputs["Metallic"].default_value = 1
        bsdf.inputs["Specular"].default_value = 0.5
        bsdf.inputs["Roughness"].default_value = math.sqrt(float(spec.get("roughness", 0)))
        surface = bsdf.outputs["BSDF"]
    else:
        bsdf = nodes.new("ShaderNodeBsdfDiffuse")
        bsdf.inputs["Color"].default_value = (*colour(spec.get("diffuse", 0.8)), 1)
        bsdf.inputs["Roughness"].default_value = 0
        surface = bsdf.outputs["BSDF"]
    if "emission" in spec and max(colour(spec["emission"])) > 0:
        emission = nodes.new("ShaderNodeEmission")
        emission.inputs["Color"].default_value = (*colour(spec["emission"]), 1)
        emission.inputs["Strength"].default_value = 1
        add = nodes.new("ShaderNodeAddShader")
        links.new(surface, add.inputs[0])
        links.new(emission.outputs["Emission"], add.inputs[1])
        # Emit from the front side only (Kousen's default): the back is the BSDF alone.
        geometry = nodes.new("ShaderNodeNewGeometry")
        mix = nodes.new("ShaderNodeMixShader")
        links.new(geometry.outputs["Backfacing"], mix.inputs["Fac"])
        links.new(add.outputs["Shader"], mix.inputs[1])
        links.new(surface, mix.inputs[2])
        surface = mix.outputs["Shader"]
    links.new(surface, output.inputs["Surface"])
    return m


def transform(steps):
    t = Matrix.Identity(4)
    for step in steps or []:
        if "scale" in step:
            s = colour(step["scale"])
            t = Matrix.Diagonal((*s, 1)) @ t
        elif "translate" in step:
            t = Matrix.Translation(Vector(step["translate"])) @ t
        elif "rotate" in step:
            r = step["rotate"]
            t = Matrix.Rotation(math.radians(r["degrees"]), 4, Vector(r["axis"])) @ t
        else:
            t = Matrix([step["matrix"][i:i + 4] for i in range(0, 16, 4)]) @ t
    return t


def add_object(name, mesh, mat, matrix=Matrix.Identity(4), smooth=False):
    obj = bpy.data.objects.new(name, mesh)
    obj.matrix_world = matrix
    mesh.materials.append(mat)
    for p in mesh.polygons:
        p.use_smooth = smooth
    scene.collection.objects.link(obj)


def uv_sphere(center, radius, segments=128, rings=64):
    verts = [(0, radius, 0)]
    for i in range(1, rings):
        theta = math.pi * i / rings
        for j in range(segments):
            phi = 2 * math.pi * j / segments
            verts.append((radius * math.sin(theta) * math.cos(phi), radius * math.cos(theta),
                          radius * math.sin(theta) * math.sin(phi)))
    verts.append((0, -radius, 0))
    faces = [(0, 1 + (j + 1) % segments, 1 + j) for j in range(segments)]
    for i in range(rings - 2):
        a, b = 1 + i * segments, 1 + (i + 1) * segments
        faces += [(a + j, a + (j + 1) % segments, b + (j + 1) % segments, b + j)
                  for j in range(segments)]
    last, bottom = 1 + (rings - 2) * segments, len(verts) - 1
    faces += [(bottom, last + j, last + (j + 1) % segments) for j in range(segments)]
    mesh = bpy.data.meshes.new("sphere")
    mesh.from_pydata([Vector(v) + Vector(center) for v in verts], [], faces)
    return mesh


def mtl_materials(obj_path):
    """An OBJ's MTL materials as Kousen reads them: Kd the diffuse reflectance, Ke emission."""
    specs, name = {}, None
    mtl_path = obj_path[:-4] + ".mtl"
    for line in open(mtl_path) if os.path.exists(mtl_path) else []:
        parts = line.split()
        if not parts or parts[0].startswith("#"):
            continue
        if parts[0] == "newmtl":
            name = parts[1]
            specs[name] = {}
        elif parts[0] == "Kd":
            specs[name]["diffuse"] = [float(v) for v in parts[1:4]]
        elif parts[0] == "Ke":
            specs[name]["emission"] = [float(v) for v in parts[1:4]]
    return specs


for i, o in enumerate(desc["objects"]):
    mat = material(o.get("material", {}), f"m{i}")
    if o["type"] == "mesh" and "file" in o:
        path = os.path.join(base, o["file"])
        before = set(bpy.data.objects)
        # Kousen's coordinates as they are: the importer's identity axes (y stays up).
        bpy.ops.wm.obj_import(filepath=path, forward_axis="Y", up_axis="Z")
        mtl = {} if "material" in o else mtl_materials(path)
        for obj in set(bpy.data.objects) - before:
            obj.matrix_world = transform(o.get("transform")) @ obj.matrix_world
            slots = obj.data.materials
            for k, m in enumerate(slots):  # the file's own materials, rebuilt; else the scene's
                key = m.name.split(".")[0] if m else None
                slots[k] = material(mtl[key], f"m{i}-{key}") if key in mtl else mat
            if not len(slots):
                slots.append(mat)
            for p in obj.data.polygons:
                p.use_smooth = not o.get("face_normals", False)
    elif o["type"] == "mesh":
        p, idx = o["positions"], o["indices"]
        mesh = bpy.data.meshes.new(f"mesh{i}")
        mesh.from_pydata([p[k:k + 3] for k in range(0, len(p), 3)], [],
                         [idx[k:k + 3] for k in range(0, len(idx), 3)])
        add_object(f"mesh{i}", mesh, mat, transform(o.get("transform")),
                   smooth="normals" in o and not o.get("face_normals", False))
    elif o["type"] == "sphere":
        add_object(f"sphere{i}", uv_sphere(o["center"], o["radius"]), mat, smooth=True)
    elif o["type"] == "plane":
        n = Vector(o["normal"]).normalized()
        t = (Vector((0, 1, 0)) if abs(n.x) > 0.9 else Vector((1, 0, 0))).cross(n).normalized()
        b = n.cross(t)
        c = Vector(o["point"])
        mesh = bpy.data.meshes.new(f"plane{i}")
        mesh.from_pydata([c + 200 * (sx * t + sy * b) for sx, sy in ((-1, -1), (1, -1), (1, 1), (-1, 1))],
                         [], [(0, 1, 2, 3)])
        if mesh.polygons[0].normal.dot(n) < 0:
            mesh.flip_normals()
        add_object(f"plane{i}", mesh, mat)
    else:
        sys.exit(f"kousen_scene.py: object type {o['type']} is not in the benchmark subset")

world = bpy.data.worlds.new("world")
world.use_nodes = True
nodes, links = world.node_tree.nodes, world.node_tree.links
background = nodes["Background"]
if "environment" in desc:
    env = desc["environment"]
    texture = nodes.new("ShaderNodeTexEnvironment")
    texture.image = bpy.data.images.load(os.path.join(base, env["file"]))
    texture.interpolation = "Closest"  # Kousen looks its texels up without filtering
    # Kousen's direction d (y up, the image's centre along -z, its u rising towards +x) is
    # Blender's lookup (-d.z, -d.x, d.y): z up, the centre along +x, u rising towards -y.
    coords, split, join = (nodes.new("ShaderNodeTexCoord"), nodes.new("ShaderNodeSeparateXYZ"),
                           nodes.new("ShaderNodeCombineXYZ"))
    flip = nodes.new("ShaderNodeVectorMath")
    flip.operation = "MULTIPLY"
    flip.inputs[1].default_value = (-1, -1, 1)
    links.new(coords.outputs["Generated"], split.inputs[0])
    links.new(split.outputs["Z"], join.inputs["X"])
    links.new(split.outputs["X"], join.inputs["Y"])
    links.new(split.outputs["Y"], join.inputs["Z"])
    links.new(join.outputs[0], flip.inputs[0])
    links.new(flip.outputs[0], texture.inputs["Vector"])
    links.new(texture.outputs["Color"], background.inputs["Color"])
    background.inputs["Strength"].default_value = float(env.get("scale", 1))
else:
    background.inputs["Color"].default_value = (*colour(desc.get("background", 0)), 1)
    background.inputs["Strength"].default_value = 1
scene.world = world

# The lecture's camera frame: z' = -V/|V|, x' = U×z'/|U×z'|, y' = z'×x' (Blender's camera also
# looks down its -z with y up).
cam = desc["camera"]
eye = Vector(cam["eye"])
view = Vector(cam["view"]) if "view" in cam else Vector(cam["look_at"]) - eye
z = -view.normalized()
x = Vector(cam.get("up", (0, 1, 0))).cross(z).normalized()
y = z.cross(x)
width, height = desc["image"]["width"], desc["image"]["height"]
camera_data = bpy.data.cameras.new("camera")
camera_data.sensor_fit = "VERTICAL"
if "screen" in cam:
    s = cam["screen"]
    camera_data.angle = 2 * math.atan((s["top"] - s["bottom"]) / 2 / s["distance"])
else:
    camera_data.angle = math.radians(cam.get("fov", 40))
camera_data.clip_start, camera_data.clip_end = 1e-3, 1e5
camera = bpy.data.objects.new("camera", camera_data)
camera.matrix_world = Matrix(((x[0], y[0], z[0], eye[0]), (x[1], y[1], z[1], eye[1]),
                              (x[2], y[2], z[2], eye[2]), (0, 0, 0, 1)))
scene.collection.objects.link(camera)
scene.camera = camera

bounces = desc.get("render", {}).get("max_depth", 8) - 1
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
cycles.caustics_reflective = cycles.caustics_refractive = True
cycles.blur_glossy = 0
scene.render.resolution_x, scene.render.resolution_y = width, height
scene.render.resolution_percentage = 100
scene.render.threads_mode = "FIXED"
scene.render.threads = 2
if out.endswith(".png"):  # for looking at: sRGB, 8 bits
    scene.render.image_settings.file_format = "PNG"
else:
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
