"""A turntable: the camera of scenes/gltf-pyramids.json circles its target, a frame per angle,
written as frame-000.png, frame-001.png, ... (ffmpeg -i frame-%03d.png makes a film of them).

    PYTHONPATH=build/python python3 examples/python/turntable.py [--frames 36] [--size 320] [--spp 16]
"""

import argparse
import json
import math
import os

import kousen

HERE = os.path.dirname(os.path.abspath(__file__))
SCENE = os.path.join(HERE, "..", "..", "scenes", "gltf-pyramids.json")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--frames", type=int, default=36)
    parser.add_argument("--size", type=int, default=320, help="image width (height: 3/4 of it)")
    parser.add_argument("--spp", type=int, default=16)
    parser.add_argument("--out", default=".")
    args = parser.parse_args()
    os.makedirs(args.out, exist_ok=True)
    with open(SCENE) as f:
        camera = json.load(f)["camera"]
    eye, target = camera["eye"], camera.get("look_at", [0, 0, 0])
    radius = math.hypot(eye[0] - target[0], eye[2] - target[2])
    start = math.atan2(eye[2] - target[2], eye[0] - target[0])
    for i in range(args.frames):
        angle = start + 2 * math.pi * i / args.frames
        position = [target[0] + radius * math.cos(angle), eye[1],
                    target[2] + radius * math.sin(angle)]
        scene = kousen.load(SCENE, **{"camera.eye": position, "image.width": args.size,
                                      "image.height": max(1, args.size * 3 // 4)})
        path = os.path.join(args.out, f"frame-{i:03d}.png")
        kousen.write_image(scene.render(spp=args.spp), path)
        print(path)


if __name__ == "__main__":
    main()
