"""A parameter sweep: the gold of scenes/materials-path.json from polished to rough, one image
per roughness, written as sweep-<roughness>.png.

    PYTHONPATH=build/python python3 examples/python/sweep.py [--size 240] [--spp 64] [--out .]
"""

import argparse
import os

import kousen

HERE = os.path.dirname(os.path.abspath(__file__))
SCENE = os.path.join(HERE, "..", "..", "scenes", "materials-path.json")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--size", type=int, default=240, help="image width (height: 9/16 of it)")
    parser.add_argument("--spp", type=int, default=64)
    parser.add_argument("--out", default=".")
    args = parser.parse_args()
    os.makedirs(args.out, exist_ok=True)
    for roughness in [0.02, 0.1, 0.25, 0.5]:
        scene = kousen.load(SCENE, **{"image.width": args.size,
                                      "image.height": max(1, args.size * 9 // 16),
                                      "materials.rough-gold.roughness": roughness})
        path = os.path.join(args.out, f"sweep-{roughness}.png")
        kousen.write_image(scene.render(spp=args.spp), path)
        print(path)


if __name__ == "__main__":
    main()
