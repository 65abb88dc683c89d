"""Pictures for bench/noise.sh: noisy | denoised | reference side by side (PNG, sRGB), a crop of
each at twice the size from the image's busiest quarter, and the adaptive render's samples per
pixel as a grey map (white: the most).
   python3 bench/noise_pictures.py NOISY DENOISED REFERENCE ADAPTIVE OUT_PREFIX"""

import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "build", "python"))
import kousen  # noqa: E402

noisy, denoised, reference, adaptive, prefix = sys.argv[1:]
images = [kousen.read_image(p) for p in (noisy, denoised, reference)]
kousen.write_image(np.ascontiguousarray(np.concatenate(images, axis=1)), prefix + "-side.png")
h, w = images[0].shape[:2]
# The crop: the quarter-size window where the reference varies most (texture, edges).
ref = images[2].mean(axis=2)
ch, cw = h // 4, w // 4
best, at = -1.0, (0, 0)
for y in range(0, h - ch + 1, ch // 2):
    for x in range(0, w - cw + 1, cw // 2):
        v = float(np.abs(np.diff(ref[y:y + ch, x:x + cw], axis=1)).mean())
        if v > best:
            best, at = v, (y, x)
y, x = at
crops = [np.repeat(np.repeat(i[y:y + ch, x:x + cw], 2, axis=0), 2, axis=1) for i in images]
kousen.write_image(np.ascontiguousarray(np.concatenate(crops, axis=1)), prefix + "-crop.png")
# Samples per pixel of the adaptive render, from its samples layer.
samples = kousen.read_layers(adaptive)["samples"]
grey = np.repeat((samples / samples.max())[:, :, None], 3, axis=2).astype(np.float32)
kousen.write_image(np.ascontiguousarray(grey), prefix + "-samples.png")
