#!/usr/bin/env bash
# Showcase throughput at 1 and 2 threads, with the BVH and with the lecture's every-object loop,
# interleaved in one run (the machine is shared and noisy): the median Mrays/s of REPS renders
# of each configuration, and the ratios.
set -euo pipefail
cd "$(dirname "$0")/.."
reps=${REPS:-5}
scene=${1:-scenes/showcase.json}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
KOUSEN_TARGET=kousen ./scripts/build.sh
# The same scene with "accelerator": "linear" (written beside it, so relative paths still work).
linear="$(dirname "$scene")/.$(basename "$scene" .json)-linear.json"
python3 -c 'import json,sys; s=json.load(open(sys.argv[1])); s.setdefault("render",{})["accelerator"]="linear"; json.dump(s,open(sys.argv[2],"w"))' "$scene" "$linear"
trap 'rm -rf "$out" "$linear"' EXIT
for ((i = 0; i < reps; ++i)); do
  for acc in bvh linear; do
    for t in 1 2; do
      file=$scene
      [[ $acc == linear ]] && file=$linear
      ./build/kousen render "$file" -q --threads "$t" -o "$out/img.exr" --stats "$out/$acc-t$t-$i.json"
    done
  done
done
python3 - "$out" "$reps" "$scene" <<'PY'
import json, statistics, sys
out, reps, scene = sys.argv[1], int(sys.argv[2]), sys.argv[3]
med = {}
for acc in ("bvh", "linear"):
    for t in (1, 2):
        runs = [json.load(open(f"{out}/{acc}-t{t}-{i}.json")) for i in range(reps)]
        med[acc, t] = statistics.median(r["mrays_per_s"] for r in runs)
        r = runs[0]
        print(f"{scene}: {r['width']}x{r['height']} {r['spp']} spp, {r['rays']['total']} rays/frame, "
              f"{acc}, {t} thread(s): median {med[acc, t]:.2f} Mrays/s "
              f"(wall {statistics.median(x['wall_s'] for x in runs):.3f} s, {reps} runs)")
for acc in ("bvh", "linear"):
    print(f"{acc}: 2-thread / 1-thread speed-up {med[acc, 2] / med[acc, 1]:.2f}x")
for t in (1, 2):
    print(f"{t} thread(s): bvh / linear {med['bvh', t] / med['linear', t]:.2f}x")
PY
