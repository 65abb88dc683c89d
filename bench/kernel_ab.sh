#!/usr/bin/env bash
# A change to the BVH traversal measured against the present one in one process, on one BVH:
# `kousen trace` is built with both (see bench/kernel_ab.py) and runs them on alternate
# repetitions of the same batch. On these shared machines timings drift by 10-20 % within
# minutes, so two binaries timed one after the other cannot show a change of a few percent; two
# kernels alternating every 50-100 ms see the same drift, and the same BVH in the same memory.
# Run against itself it gives B/A = 0.99-1.01 on shadow and diffuse batches (up to ±0.05 on
# random rays while the host is busy).
#   bench/kernel_ab.sh VARIANT.cpp MESH RAYS [--occluded] [-- MESH RAYS [--occluded]]...
# VARIANT.cpp is a version of src/kousen/accel/bvh8.cpp; the present working tree is A. Prints,
# for each batch, the best and median nanoseconds a ray of each (THREADS threads, default one;
# REPS repetitions each, first two dropped) and their ratios. Built into build-ab/.
set -euo pipefail
(($# >= 3)) || { sed -n 2,12p "$0" >&2; exit 2; }
# Paths as given, from where the script was started.
args=()
for a in "$@"; do
  [[ $a == --occluded || $a == -- ]] && args+=("$a") || args+=("$(realpath "$a")")
done
set -- "${args[@]}"
cd "$(dirname "$0")/.."
variant=$1
shift
reps=${REPS:-11}
./scripts/setup.sh >&2
tree=build-ab/tree
# A copy of the tracked sources (as they are in the working tree), refreshed file by file so
# that the build stays incremental; the two files the A/B build changes are copied afresh.
patched="src/kousen/accel/bvh8.cpp apps/kousen/trace_command.cpp"
git ls-files -z | while IFS= read -r -d '' f; do
  [[ -f $f ]] || continue
  if [[ " $patched " == *" $f "* ]] || ! cmp -s "$f" "$tree/$f"; then
    mkdir -p "$tree/$(dirname "$f")"
    cp "$f" "$tree/$f"
  fi
done
python3 bench/kernel_ab.py "$tree" "$variant"
(cd "$tree" && KOUSEN_BUILD_DIR=../build KOUSEN_TARGET=kousen ./scripts/build.sh \
  -DKOUSEN_BUILD_TESTS=OFF -DKOUSEN_BUILD_BENCH=OFF -DCMAKE_CXX_FLAGS="-falign-functions=64 -falign-loops=64" >&2)
while (($# >= 2)); do
  mesh=$1 rays=$2
  shift 2
  occ=()
  if (($#)) && [[ $1 == --occluded ]]; then occ=(--occluded); shift; fi
  if (($#)) && [[ $1 == -- ]]; then shift; fi
  printf '%s %s %s: ' "$(basename "$mesh")" "$(basename "$rays")" "${occ[*]:-}"
  build-ab/build/kousen trace "$mesh" "$rays" --threads "${THREADS:-1}" --reps $((2 * reps + 2)) "${occ[@]}" \
    2>&1 >/dev/null | grep '^AB' | sed 's/^AB //'
done
