#!/usr/bin/env bash
# Where the time of whole renders goes: `perf record` (software clock, 2 threads) of each
# benchmark scene with this tree's kousen and with BASE's (built by bench/scenes.sh into
# build-scenes/), printing the functions above 2% of the samples side by side.
#   BASE=198f35c ./bench/profiles.sh
set -euo pipefail
cd "$(dirname "$0")/.."
command -v perf > /dev/null || { echo "profiles.sh: needs perf (Debian's linux-perf)" >&2; exit 1; }
base=build-scenes/base-src/build/kousen
[[ -x $base ]] || { echo "profiles.sh: run bench/scenes.sh rtiow first (it builds $base)" >&2; exit 1; }
KOUSEN_TARGET=kousen ./scripts/build.sh >&2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
shared=../shared/scenes
./build/kousen convert ../shared/data/bitterli/veach-mis/scene-v4.pbrt "$work/veach.json" 2> /dev/null
scenes=(
  "lecture|$shared/pov-lecture/lecture.json --spp 4"
  "rtiow|$shared/rtiow/rtiow.json --spp 4"
  "cornell|scenes/cornell-box-path.json --spp 16"
  "bunny-dragon|bench/scenes/bunny-dragon-env.json --spp 16"
  "veach-mis|$work/veach.json --spp 8 --width 640 --height 360"
)
for entry in "${scenes[@]}"; do
  name=${entry%%|*} args=${entry#*|}
  for which in base now; do
    bin=./build/kousen
    [[ $which == base ]] && bin=$base
    # shellcheck disable=SC2086
    perf record -q -F 2000 -o "$work/$name.$which.data" $bin render $args --threads 2 -q \
      -o "$work/out.exr" 2> /dev/null
    perf report -i "$work/$name.$which.data" --no-children --sort symbol 2> /dev/null |
      grep -v '^#' | grep '%' | sed 's/\[\.\] //; s/^ *//' |
      awk '{p=$1; sub(/%/,"",p); if (p+0 >= 2) {$1=""; print p "\t" substr($0,2)}}' |
      sed 's/(.*//' | head -12 > "$work/$name.$which.txt"
  done
  echo "### $name ($args)"
  echo
  echo "| at $( [[ -n ${BASE:-} ]] && echo "$BASE" || echo base) | % | now | % |"
  echo "|---|---|---|---|"
  paste -d'\t' "$work/$name.base.txt" "$work/$name.now.txt" |
    awk -F'\t' '{printf "| %s | %s | %s | %s |\n", $2, $1, $4, $3}'
  echo
done
