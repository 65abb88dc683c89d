#!/usr/bin/env bash
# Kousen's tracer against Embree 3 on the same rays, counted rather than timed: instructions,
# simulated L1 data-cache misses and mispredicted branches per ray, from Valgrind's cachegrind. On these shared machines a timing moves by 5-20 % between runs; these counts do
# not move at all, so they show changes of a few percent that timings cannot.
# Valgrind 3.19 cannot run AVX-512, so both tracers run AVX2 code here: Kousen built for
# x86-64-v3 (into build-counts/), and Embree picks its AVX2 kernels from what Valgrind's CPUID
# reports. Each tracer runs the batch once and three times; the difference, divided by twice
# the rays, is what one ray costs (loading the mesh and building the BVH drop out).
#   MESHES="a.obj b.ply" KINDS="diffuse shadow" COUNT=20000 ./bench/instruction_counts.sh
set -euo pipefail
cd "$(dirname "$0")/.."
count=${COUNT:-20000}
kinds=${KINDS:-primary diffuse random shadow}
./scripts/setup.sh --bench >&2
KOUSEN_BUILD_DIR=build-counts ./scripts/build.sh -DKOUSEN_MARCH=x86-64-v3 \
  -DKOUSEN_BUILD_TESTS=OFF >&2
build=build-counts
[[ -x $build/bench/embree_trace ]] || { echo "Embree was not found at configure time" >&2; exit 1; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
data=../shared/data
if [[ -z ${MESHES:-} ]]; then
  [[ -d $data ]] || { echo "needs ../shared/data (or MESHES=...)" >&2; exit 1; }
  MESHES="$data/meshes/stanford-bunny.obj $data/meshes/happy-buddha-100k.obj
    $data/bitterli/dining-room/models"
fi

# counts REPS COMMAND...: "instructions L1d-misses mispredicts" of COMMAND --reps REPS
counts() {
  local reps=$1
  shift
  valgrind --tool=cachegrind --cache-sim=yes --branch-sim=yes --cachegrind-out-file=/dev/null \
    "$@" --threads 1 --reps "$reps" 2>&1 >/dev/null |
    awk '/ I +refs:/ {i=$4} / D1 +misses:/ {d=$4} / Mispredicts:/ {m=$3}
         END {gsub(",", "", i); gsub(",", "", d); gsub(",", "", m); if (i == "") exit 1; print i, d, m}'
}

echo "| mesh | rays | instructions/ray K / E | ratio | L1d misses/ray K / E | mispredicted branches/ray K / E |"
echo "|---|---|---|---|---|---|"
for mesh in $MESHES; do
  name=$(basename "$mesh")
  [[ $name == models ]] && name=dining-room
  for kind in $kinds; do
    rays=$work/$name.$kind.rays
    $build/kousen rays "$mesh" --kind "$kind" -n "$count" -o "$rays" 2>/dev/null
    occ=()
    [[ $kind == shadow ]] && occ=(--occluded)
    k=("$build/kousen" trace "$mesh" "$rays" "${occ[@]}")
    e=("$build/bench/embree_trace" "$mesh" "$rays" "${occ[@]}")
    row=("$(counts 1 "${k[@]}") $(counts 3 "${k[@]}")" "$(counts 1 "${e[@]}") $(counts 3 "${e[@]}")")
    awk -v name="$name" -v kind="$kind" -v n="$count" -v k="${row[0]}" -v e="${row[1]}" 'BEGIN {
      split(k, a, " "); split(e, b, " ")
      for (j = 1; j <= 3; ++j) { K[j] = (a[j + 3] - a[j]) / (2 * n); E[j] = (b[j + 3] - b[j]) / (2 * n) }
      printf "| %s | %s | %.0f / %.0f | %.2f | %.2f / %.2f | %.2f / %.2f |\n",
             name, kind, K[1], E[1], K[1] / E[1], K[2], E[2], K[3], E[3]
    }'
  done
done
