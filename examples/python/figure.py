"""A figure with matplotlib: the Cornell box at 1, 4 and 16 samples a pixel beside a reference,
each titled with its RMSE against it, saved as figure.png.

    PYTHONPATH=build/python python3 examples/python/figure.py [--size 128] [--reference-spp 256]
"""

import argparse
import os

import matplotlib

matplotlib.use("Agg")  # no display needed
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import kousen  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
SCENE = os.path.join(HERE, "..", "..", "scenes", "cornell-box-path.json")


def display(image):
    """Linear values to sRGB for the screen."""
    c = np.clip(image, 0, 1)
    return np.where(c <= 0.0031308, 12.92 * c, 1.055 * c ** (1 / 2.4) - 0.055)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--size", type=int, default=128)
    parser.add_argument("--reference-spp", type=int, default=256)
    parser.add_argument("--out", default="figure.png")
    args = parser.parse_args()
    scene = kousen.load(SCENE, **{"image.width": args.size, "image.height": args.size})
    reference = scene.render(spp=args.reference_spp, seed=1)
    counts = [1, 4, 16]
    fig, axes = plt.subplots(1, len(counts) + 1, figsize=(3 * (len(counts) + 1), 3.3))
    for ax, spp in zip(axes, counts):
        image = scene.render(spp=spp)
        ax.imshow(display(image))
        ax.set_title(f"{spp} spp, RMSE {kousen.compare(image, reference)['rmse']:.3f}")
    axes[-1].imshow(display(reference))
    axes[-1].set_title(f"reference, {args.reference_spp} spp")
    for ax in axes:
        ax.axis("off")
    fig.tight_layout()
    fig.savefig(args.out, dpi=100)
    print(args.out)


if __name__ == "__main__":
    main()
