#!/usr/bin/env python3
"""Writes the metaball benchmark scenes: the same 5-ball blob for Kousen (JSON) and POV-Ray
(blob primitive, same field (1 - r²/R²)², same camera, light and resolution, no antialiasing:
one primary ray per pixel in both), and a 10,000-ball group for Kousen."""
import json, math, random, sys

out = sys.argv[1]
W, H = 640, 480
eye, look, fov = [0, 2.2, 6.5], [0, 0.7, 0], 38.0
light = [-3, 6, 4]
balls = [([-1.0, 0.75, 0.0], 1.2, 1), ([0.2, 0.95, 0.2], 1.0, 1), ([1.2, 0.65, -0.2], 1.1, 1),
         ([0.3, 1.75, -0.3], 0.8, 1), ([0.35, 0.9, 0.9], 0.6, -0.8)]
T = 0.5

def kousen(ball_list, threshold):
    return {
        "camera": {"eye": eye, "look_at": look, "fov": fov},
        "image": {"width": W, "height": H, "spp": 1},
        "render": {"max_depth": 0},
        "background": [0.25, 0.3, 0.45], "ambient": [0.12, 0.12, 0.12],
        "lights": [{"type": "point", "position": light, "intensity": [0.85, 0.85, 0.85]}],
        "objects": [
            {"type": "plane", "point": [0, 0, 0], "normal": [0, 1, 0], "material": {"diffuse": 0.65}},
            {"type": "metaballs", "threshold": threshold, "material":
             {"diffuse": [0.85, 0.35, 0.15], "specular": 0.5, "shininess": 50},
             "balls": [{"center": c, "radius": r, "strength": s} for c, r, s in ball_list]}]}

json.dump(kousen(balls, T), open(f"{out}/blob5.json", "w"))

# POV-Ray is left-handed: 'right -x' makes its camera right-handed like Kousen's.
hfov = 2 * math.degrees(math.atan(math.tan(math.radians(fov / 2)) * W / H))
v = lambda p: f"<{p[0]}, {p[1]}, {p[2]}>"
pov = ["#version 3.7;",
       f"camera {{ location {v(eye)} right -x*{W}/{H} up y angle {hfov} look_at {v(look)} }}",
       f"background {{ rgb <0.25, 0.3, 0.45> }}",
       "global_settings { ambient_light rgb <1, 1, 1> assumed_gamma 1 }",
       f"light_source {{ {v(light)} rgb <0.85, 0.85, 0.85> }}",
       "plane { y, 0 pigment { rgb 0.65 } finish { ambient 0.12 diffuse 1 } }",
       f"blob {{ threshold {T}"]
pov += [f"  sphere {{ {v(c)}, {r}, {s} }}" for c, r, s in balls]
pov += ["  pigment { rgb <0.85, 0.35, 0.15> } finish { ambient 0.12 diffuse 1 phong 0.5 phong_size 50 } }"]
open(f"{out}/blob5.pov", "w").write("\n".join(pov) + "\n")

# 10,000 small balls on a wavy sheet, seen from above at an angle.
rng = random.Random(1)
many = []
for i in range(10000):
    x, z = rng.uniform(-6, 6), rng.uniform(-6, 6)
    many.append(([x, 0.6 + 0.3 * math.sin(x) * math.cos(z) + rng.uniform(-0.1, 0.1), z],
                 rng.uniform(0.2, 0.35), 1))
json.dump(kousen(many, 0.4), open(f"{out}/blob10k.json", "w"))
