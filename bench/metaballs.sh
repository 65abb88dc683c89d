#!/usr/bin/env bash
# Metaballs: Kousen on a 5-ball blob and a 10,000-ball group, and POV-Ray 3.7 on the same blob
# (its blob primitive, same field, camera, light, 640×480, no antialiasing, 2 threads), run
# interleaved REPS times in one go. Prints medians.
set -euo pipefail
cd "$(dirname "$0")/.."
reps=${REPS:-5}
./scripts/setup.sh --bench
KOUSEN_TARGET=kousen ./scripts/build.sh
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
python3 bench/metaballs.py "$out"
now() { date +%s.%N; }
for ((i = 0; i < reps; ++i)); do
  for scene in blob5 blob10k; do
    s=$(now)
    ./build/kousen render "$out/$scene.json" -q --threads 2 -o "$out/$scene.png" --stats "$out/$scene-$i.json"
    echo "$(now) - $s" | bc > "$out/$scene-$i.wall"
  done
  s=$(now)
  (cd "$out" && povray -iblob5.pov +W640 +H480 -A +WT2 -D +oblob5-pov.png +FN) 2> "$out/pov-$i.log" >/dev/null
  echo "$(now) - $s" | bc > "$out/pov-$i.wall"
done
python3 - "$out" "$reps" <<'PY'
import json, re, statistics, sys
out, reps = sys.argv[1], int(sys.argv[2])
med = lambda xs: statistics.median(xs)
wall = lambda name: med(float(open(f"{out}/{name}-{i}.wall").read()) for i in range(reps))
for scene in ("blob5", "blob10k"):
    runs = [json.load(open(f"{out}/{scene}-{i}.json")) for i in range(reps)]
    print(f"kousen {scene}: render {med(r['wall_s'] for r in runs):.3f} s, "
          f"{med(r['mrays_per_s'] for r in runs):.2f} Mrays/s ({runs[0]['rays']['total']} rays), "
          f"whole process {wall(scene):.3f} s")
def pov_render(i):
    m = re.search(r"Trace Time:.*?\((\d+\.\d+) seconds\)", open(f"{out}/pov-{i}.log").read())
    return float(m.group(1)) if m else float("nan")
kousen_render = med(json.load(open(f"{out}/blob5-{i}.json"))["wall_s"] for i in range(reps))
pov = med(pov_render(i) for i in range(reps))
print(f"povray blob5: trace {pov:.3f} s (its own report), whole process {wall('pov'):.3f} s")
print(f"povray / kousen on blob5: render {pov / kousen_render:.2f}x, whole process {wall('pov') / wall('blob5'):.2f}x")
PY
keep=${KOUSEN_BENCH_OUT:-/tmp/kousen-bench}
mkdir -p "$keep"
cp "$out/blob5.png" "$keep/blob5-kousen.png"
cp "$out/blob5-pov.png" "$keep/blob5-povray.png"
cp "$out/blob10k.png" "$keep/blob10k-kousen.png"
echo "images: $keep"
