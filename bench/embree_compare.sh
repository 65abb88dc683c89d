#!/usr/bin/env bash
# Kousen's tracer against Embree 3 on the same meshes and the same rays, in one run: for each
# mesh and ray kind (primary, diffuse, random, shadow), at 1 and 2 threads, the median of REPS
# traces of COUNT rays by each, their ratio, build times (median of BUILD_REPS builds, default 5;
# the first build is in the JSON lines too), BVH bytes, peak memory and the ray-by-ray
# agreement (../shared/formats/rays.md). The speed is measured with both tracers in one process,
# alternating trace by trace, so that both see the same machine; builds and memory with each in
# a process of its own. Writes a markdown table to stdout and the plot of
# Mrays/s against triangle count to PLOT (default docs/images/mrays-vs-triangles.svg).
# ROBUST=1 compares with Embree's watertight mode (RTC_SCENE_FLAG_ROBUST), which promises what
# Kousen always gives, instead of its default one. ISA=avx2 runs Embree's AVX2 kernels (faster
# on this machine than its AVX-512 default; rtcNewDevice("isa=avx2")).
#   MESHES="a.obj b.ply" COUNT=1000000 REPS=5 [ROBUST=1] ./bench/embree_compare.sh
set -euo pipefail
cd "$(dirname "$0")/.."
count=${COUNT:-1000000}
reps=${REPS:-5}
build_reps=${BUILD_REPS:-5}
robust=()
[[ ${ROBUST:-0} == 1 ]] && robust=(--robust)
[[ -n ${ISA:-} ]] && robust+=(--isa "$ISA")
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
  done
  # Builds and peak memory, each tracer in a process of its own (BUILD_REPS builds, one trace of
  # the primary batch): in one process, each one's builds change the C library's heap under the
  # other's, and Kousen's repeated builds of the armadillo took 16-18 ms there against 10-11
  # alone (one thread; Embree's unchanged).
  for t in 1 2; do
    /usr/bin/time -f %M -o "$work/k.rss.$t" ./build/kousen trace "$mesh" \
      "$work/$name.primary.rays" --threads $t --build-reps "$build_reps" > "$work/k.build.$t"
    /usr/bin/time -f %M -o "$work/e.rss.$t" ./build/bench/embree_trace "$mesh" \
      "$work/$name.primary.rays" --threads $t --build-reps "$build_reps" "${robust[@]}" \
      > "$work/e.build.$t"
  done
  for kind in primary diffuse random shadow; do
    occ=""
    [[ $kind == shadow ]] && occ=--occluded
    for t in 1 2; do
      # The speed: both tracers in one process, their repetitions alternating (embree_trace.cpp).
      ./build/bench/embree_trace "$mesh" "$work/$name.$kind.rays" --threads $t --reps "$reps" \
        $occ "${robust[@]}" -o "$work/e.hits" --kousen --kousen-hits "$work/k.hits" \
        > "$work/both.json"
      grep '"tracer":"kousen"' "$work/both.json" > "$work/k.json"
      grep -v '"tracer":"kousen"' "$work/both.json" > "$work/e.json"
      python3 bench/summarize_trace.py "$name" "$kind" "$work/k.json" "$work/e.json" \
        "$work/k.hits" "$work/e.hits" "$work/k.build.$t" "$work/e.build.$t" \
        "$work/k.rss.$t" "$work/e.rss.$t" >> "$work/rows.jsonl"
    done
  done
  rm -f "$work/$name".*.rays
done
python3 bench/summarize_trace.py --table "$work/rows.jsonl"
python3 bench/plot_trace.py "$work/rows.jsonl" "${PLOT:-docs/images/mrays-vs-triangles.svg}"
