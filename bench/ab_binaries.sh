#!/usr/bin/env bash
# Two kousen binaries side by side (A B A B ..., REPS times; medians and the ratio B/A): whole
# renders of the repository's and ../shared's scenes, and `kousen trace` on a mesh's rays. For
# changes that must not change speed (a refactoring): build the other commit in a worktree.
#   bench/ab_binaries.sh A_BINARY [B_BINARY]   (REPS=5; B defaults to build/kousen)
set -euo pipefail
cd "$(dirname "$0")/.."
a=${1:?usage: ab_binaries.sh A_BINARY [B_BINARY]}
b=${2:-build/kousen}
reps=${REPS:-5}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cases=(
  "lecture 1 spp|render ../shared/scenes/pov-lecture/lecture.json --spp 1"
  "RTiOW 16 spp|render ../shared/scenes/rtiow/rtiow.json --spp 16 --width 600 --height 338"
  "Cornell box, path, 16 spp|render scenes/cornell-box-path.json --spp 16"
  "materials, path|render scenes/materials-path.json"
  "showcase|render scenes/showcase.json"
)
mesh=../shared/data/meshes/stanford-dragon-100k.obj
if [[ -f $mesh ]]; then
  "$b" rays "$mesh" --kind diffuse -n 1000000 -o "$work/dragon.rays" >/dev/null 2>&1
  cases+=("trace: dragon, diffuse rays (s)|trace $mesh $work/dragon.rays --reps 3")
fi
seconds() {  # whole process, or the median trace time the command reports
  local bin=$1 args=$2 start end
  if [[ $args == trace* ]]; then
    "$bin" $args --threads 2 2>/dev/null | sed 's/.*"median_s":\([0-9.e-]*\).*/\1/'
    return
  fi
  start=$(date +%s.%N)
  "$bin" $args --threads 2 -q -o "$work/out.png" >/dev/null 2>&1
  end=$(date +%s.%N)
  echo "$end - $start" | bc
}
median() { sort -g | awk '{v[NR]=$1} END {print (NR % 2) ? v[(NR+1)/2] : (v[NR/2]+v[NR/2+1])/2}'; }
echo "| case | A (s) | B (s) | B/A |"
echo "|---|---|---|---|"
for c in "${cases[@]}"; do
  name=${c%%|*} args=${c#*|}
  ta=() tb=()
  for ((r = 0; r < reps; ++r)); do
    ta+=("$(seconds "$a" "$args")")
    tb+=("$(seconds "$b" "$args")")
  done
  ma=$(printf '%s\n' "${ta[@]}" | median) mb=$(printf '%s\n' "${tb[@]}" | median)
  printf '| %s | %.3f | %.3f | %.3f |\n' "$name" "$ma" "$mb" "$(echo "$mb / $ma" | bc -l)"
done
