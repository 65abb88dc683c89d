#!/usr/bin/env bash
# Kousen's path tracer against Blender Cycles 3.4 (Debian's blender, CPU, 2 threads) on one
# scene or all three benchmark scenes: the time each needs to reach the noise Cycles reaches in
# 60 s. bench/cycles/kousen_scene.py builds the Kousen scene in Blender (box filter of a pixel,
# no denoising, no adaptive sampling, no clamping, the same path length; where the materials
# differ, its header says how). Each renderer's error is the RMSE against its own high-spp
# reference (REF_FACTOR times the spp Cycles renders in 60 s), with that reference's own noise
# (from two independent renders at a quarter of those spp, scaled) removed; so a renderer is
# judged by how fast its noise falls, not by how far its materials are from the other's. The
# two references' RMSE is printed as well: how far apart the two pictures are.
# Time: each render call's wall time without process start-up (Cycles: bpy.ops.render.render,
# scene sync and BVH build included; Kousen: --stats wall_s), Kousen's and Cycles' renders
# alternating spp by spp.
#   ./bench/cycles_scene.sh cornell|bunny-dragon|veach-mis|all
set -euo pipefail
cd "$(dirname "$0")/.."
which=${1:-all}
ref_factor=${REF_FACTOR:-4}
budget=${BUDGET:-60}
./scripts/setup.sh --bench >&2
./scripts/build.sh >&2
work=${WORK:-$(mktemp -d)}
mkdir -p "$work"

# The scenes: Kousen JSON files the Blender script reads too.
scene_file() {
  case $1 in
    cornell) echo "$PWD/scenes/cornell-box-path.json" ;;
    bunny-dragon) echo "$PWD/bench/scenes/bunny-dragon-env.json" ;;
    veach-mis)
      # Veach's MIS scene (Bitterli's pbrt-v4 version) through Kousen's importer, at 640 × 360
      # with the box filter both renderers share.
      local f=$work/veach-mis.json
      ./build/kousen convert ../shared/data/bitterli/veach-mis/scene-v4.pbrt "$f.tmp" >&2
      python3 -c 'import json,sys; s=json.load(open(sys.argv[1])); s["image"].update(width=640, height=360, filter="box"); json.dump(s, open(sys.argv[2], "w"))' "$f.tmp" "$f"
      echo "$f" ;;
    *) echo "cycles_scene.sh: unknown scene '$1' (cornell, bunny-dragon, veach-mis, all)" >&2; exit 2 ;;
  esac
}

kousen() {  # scene spp seed out -> seconds
  ./build/kousen render "$1" --threads 2 --spp "$2" --seed "$3" -q -o "$4" --stats "$4.json"
  python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["wall_s"])' "$4.json"
}
cycles() {  # scene spp seed out -> seconds
  blender -b --factory-startup -P bench/cycles/kousen_scene.py -- "$1" "$2" "$3" "$4" 2>/dev/null |
    python3 -c 'import json,sys; print([json.loads(l) for l in sys.stdin if l.startswith("{")][0]["render_s"])'
}
rmse() { ./build/kousen compare "$1" "$2" | python3 -c 'import json,sys; print(json.load(sys.stdin)["rmse"])'; }

compare_scene() {
  local name=$1 scene dir
  scene=$(scene_file "$name")
  dir=$work/$name
  mkdir -p "$dir"
  # How many spp Cycles renders in the budget, from a short render (its start-up included).
  local probe n60
  probe=$(cycles "$scene" 16 1 "$dir/probe.exr")
  n60=$(python3 -c "print(max(8, int(16 * $budget / $probe)))")
  local quarter=$((n60 / 4)) half=$((n60 / 2)) ref=$((n60 * ref_factor))
  echo "$name: Cycles about $n60 spp in $budget s" >&2
  rows=()
  for spp in $quarter $half $n60; do
    rows+=("kousen $spp $(kousen "$scene" "$spp" 7 "$dir/k$spp.exr")")
    rows+=("cycles $spp $(cycles "$scene" "$spp" 7 "$dir/c$spp.exr")")
  done
  kousen "$scene" "$ref" 1000 "$dir/kref.exr" > /dev/null
  cycles "$scene" "$ref" 1000 "$dir/cref.exr" > /dev/null
  # The references' noise, from a second render at a quarter of n60 spp.
  kousen "$scene" "$quarter" 8 "$dir/k$quarter-b.exr" > /dev/null
  cycles "$scene" "$quarter" 8 "$dir/c$quarter-b.exr" > /dev/null
  local kpair cpair
  kpair=$(rmse "$dir/k$quarter.exr" "$dir/k$quarter-b.exr")
  cpair=$(rmse "$dir/c$quarter.exr" "$dir/c$quarter-b.exr")
  for i in "${!rows[@]}"; do
    read -r r spp s <<< "${rows[$i]}"
    rows[$i]="$r $spp $s $(rmse "$dir/${r:0:1}$spp.exr" "$dir/${r:0:1}ref.exr")"
  done
  printf '%s\n' "${rows[@]}" > "$dir/rows"
  python3 - "$name" "$budget" "$quarter" "$ref" "$kpair" "$cpair" \
    "$(rmse "$dir/kref.exr" "$dir/cref.exr")" "$dir/rows" <<'PY'
import math, sys
name, budget, quarter, ref = sys.argv[1], float(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4])
pair = {"kousen": float(sys.argv[5]), "cycles": float(sys.argv[6])}
between = float(sys.argv[7])
lines = open(sys.argv[8]).read().split("\n")
# A render's variance is pair²/2 at `quarter` spp; the reference's is that times quarter/ref.
ref_var = {r: p * p / 2 * quarter / ref for r, p in pair.items()}
points = {}
print(f"| {name} | spp | render s | RMSE vs own reference | noise (reference's removed) |")
print("|---|---|---|---|---|")
for line in sorted(filter(None, lines), key=lambda l: (l.split()[0] != "kousen", int(l.split()[1]))):
    r, spp, s, e = line.split()
    s, e = float(s), float(e)
    clean = math.sqrt(max(0.0, e * e - ref_var[r]))
    points.setdefault(r, []).append((s, clean))
    print(f"| {r} | {spp} | {s:.2f} | {e:.5f} | {clean:.5f} |")
def at_time(pts, t):  # log-log through the two points around t (or the nearest two)
    p = sorted(pts)
    for (t0, e0), (t1, e1) in zip(p, p[1:]):
        if t <= t1 or (t1, e1) == p[-1]:
            return e0 * (e1 / e0) ** (math.log(t / t0) / math.log(t1 / t0))
def time_at(pts, e):
    p = sorted(pts)
    for (t0, e0), (t1, e1) in zip(p, p[1:]):
        if e >= e1 or (t1, e1) == p[-1]:
            return t0 * (t1 / t0) ** (math.log(e0 / e) / math.log(e0 / e1))
target = at_time(points["cycles"], budget)
t = time_at(points["kousen"], target)
fit = {r: sum(e * math.sqrt(s) for s, e in p) / len(p) for r, p in points.items()}
t_fit = (fit["kousen"] / (fit["cycles"] / math.sqrt(budget))) ** 2
print(f"\nCycles' noise at {budget:.0f} s: {target:.5f}. Kousen reaches it in {t:.1f} s, "
      f"{t / budget:.2f}× Cycles' time (fitting noise·√time to each: {t_fit / budget:.2f}×); "
      f"goal ≤ 0.25×: {'met' if t / budget <= 0.25 else 'NOT met'}.")
print(f"The two references differ by RMSE {between:.5f} (their noise alone: about "
      f"{math.sqrt(ref_var['kousen'] + ref_var['cycles']):.5f}).")
PY
  echo
}

if [[ $which == all ]]; then
  for s in cornell bunny-dragon veach-mis; do compare_scene "$s"; done
else
  compare_scene "$which"
fi
