#!/usr/bin/env bash
# Kousen's tracer against Embree 3 on the same meshes and the same rays, in one run: for each
# mesh and ray kind (primary, diffuse, random, shadow), at 1 and 2 threads, the median of REPS
# traces of COUNT rays by each, their ratio, build times (median of BUILD_REPS builds, default 5;
# the first build of each process is in the JSON lines too), BVH bytes and the ray-by-ray
# agreement (../shared/formats/rays.md). Writes a markdown table to stdout and the plot of
# Mrays/s against triangle count to PLOT (default docs/images/mrays-vs-triangles.svg).
#   MESHES="a.obj b.ply" COUNT=1000000 REPS=5 ./bench/embree_compare.sh
set -euo pipefail
cd "$(dirname "$0")/.."
count=${COUNT:-1000000}
reps=${REPS:-5}
build_reps=${BUILD_REPS:-5}
./scripts/setup.sh --bench >&2
./scripts/build.sh >&2
[[ -x build/bench/embree_trace ]] || { echo "Embree was not found at configure time" >&2; exit 1; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
data=../shared/data
if [[ -z ${MESHES:-} ]]; then
  [[ -d $data ]] || { echo "needs ../shared/data (or MESHES=...)" >&2; exit 1; }
  ./build/bench/make_mesh "$work/sphere-1M.ply" 1000000 --bumpy >&2
  ./build/bench/make_mesh "$work/sphere-5M.ply" 5000000 --bumpy >&2
  MESHES="$data/meshes/stanford-bunny.obj $data/meshes/stanford-dragon-100k.obj
    $data/meshes/happy-buddha-100k.obj $data/meshes/igea.ply $data/meshes/armadillo-remeshed.obj
    $data/bitterli/dining-room/models $work/sphere-1M.ply $work/sphere-5M.ply"
fi
for mesh in $MESHES; do
  name=$(basename "$mesh")
  [[ $name == models ]] && name=dining-room
  for kind in primary diffuse random shadow; do
    ./build/kousen rays "$mesh" --kind $kind -n "$count" -o "$work/$name.$kind.rays" 2>/dev/null
    occ=""
    [[ $kind == shadow ]] && occ=--occluded
    for t in 1 2; do
      /usr/bin/time -f %M -o "$work/k.rss" ./build/kousen trace "$mesh" "$work/$name.$kind.rays" \
        --threads $t --reps "$reps" --build-reps "$build_reps" $occ -o "$work/k.hits" > "$work/k.json"
      /usr/bin/time -f %M -o "$work/e.rss" ./build/bench/embree_trace "$mesh" "$work/$name.$kind.rays" \
        --threads $t --reps "$reps" --build-reps "$build_reps" $occ -o "$work/e.hits" > "$work/e.json"
      python3 bench/summarize_trace.py "$name" "$kind" "$work/k.json" "$work/e.json" \
        "$work/k.hits" "$work/e.hits" "$work/k.rss" "$work/e.rss" >> "$work/rows.jsonl"
    done
  done
done
python3 bench/summarize_trace.py --table "$work/rows.jsonl"
python3 bench/plot_trace.py "$work/rows.jsonl" "${PLOT:-docs/images/mrays-vs-triangles.svg}"
