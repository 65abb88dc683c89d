#!/usr/bin/env bash
# The Stanford bunny (69k triangles) with a few spheres and a plane, rendered with the BVH and
# with the lecture's brute-force loop, same image, same rays, one run: prints both rates and
# the speed-up. Needs ../shared/data (the bunny).
set -euo pipefail
cd "$(dirname "$0")/.."
[[ -f ../shared/data/meshes/stanford-bunny.obj ]] || { echo "needs ../shared/data/meshes/stanford-bunny.obj" >&2; exit 1; }
size=${SIZE:-160x120}
w=${size%x*} h=${size#*x}
out=$(mktemp -d)
KOUSEN_TARGET=kousen ./scripts/build.sh
sed 's/"accelerator": *"[a-z]*", *//; s/"render": {/"render": {"accelerator": "linear", /' \
  bench/scenes/bunny.json > bench/scenes/.bunny-linear.json
trap 'rm -rf "$out" bench/scenes/.bunny-linear.json' EXIT
./build/kousen render bench/scenes/bunny.json -q --width "$w" --height "$h" -o "$out/bvh.exr" --stats "$out/bvh.json"
./build/kousen render bench/scenes/.bunny-linear.json -q --width "$w" --height "$h" -o "$out/linear.exr" --stats "$out/linear.json"
python3 - "$out" <<'PY'
import json, sys
b = json.load(open(f"{sys.argv[1]}/bvh.json")); l = json.load(open(f"{sys.argv[1]}/linear.json"))
assert b["rays"] == l["rays"], "the two renders cast different rays"
print(f"{b['width']}x{b['height']}, {b['rays']['total']} rays, {b['threads']} threads")
print(f"bvh:    {b['wall_s']:.4f} s, {b['mrays_per_s']:.3f} Mrays/s")
print(f"linear: {l['wall_s']:.4f} s, {l['mrays_per_s']:.4f} Mrays/s")
print(f"speed-up: {l['wall_s'] / b['wall_s']:.0f}x")
PY
