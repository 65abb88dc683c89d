#!/usr/bin/env bash
# Showcase throughput at 1 and 2 threads, interleaved in one run (the machine is shared and
# noisy): prints the median Mrays/s of REPS renders for each thread count, and their ratio.
set -euo pipefail
cd "$(dirname "$0")/.."
reps=${REPS:-5}
scene=${1:-scenes/showcase.json}
out=$(mktemp -d)
./scripts/build.sh
for ((i = 0; i < reps; ++i)); do
  for t in 1 2; do
    ./build/kousen render "$scene" -q --threads "$t" -o "$out/img.exr" --stats "$out/t$t-$i.json"
  done
done
python3 - "$out" "$reps" "$scene" <<'PY'
import json, statistics, sys
out, reps, scene = sys.argv[1], int(sys.argv[2]), sys.argv[3]
med = {}
for t in (1, 2):
    runs = [json.load(open(f"{out}/t{t}-{i}.json")) for i in range(reps)]
    med[t] = statistics.median(r["mrays_per_s"] for r in runs)
    r = runs[0]
    print(f"{scene}: {r['width']}x{r['height']} {r['spp']} spp, {r['rays']['total']} rays/frame, "
          f"{t} thread(s): median {med[t]:.2f} Mrays/s "
          f"(wall {statistics.median(x['wall_s'] for x in runs):.3f} s, {reps} runs)")
print(f"2-thread / 1-thread speed-up: {med[2] / med[1]:.2f}x")
PY
rm -rf "$out"
