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
    # "12.34%  [.] kousen::Bvh8::intersect(kousen::Ray const&) const": the share and the name
    # without its parameters (but with "(anonymous namespace)" kept).
    perf report -i "$work/$name.$which.data" --no-children --sort symbol --stdio -q 2> /dev/null |
      python3 -c '
import re, sys
rows = []
for line in sys.stdin:
    m = re.match(r"\s*([0-9.]+)%\s+\[[^]]*\]\s+(.*)", line)
    if not m or float(m.group(1)) < 2: continue
    name = re.split(r"\s{2,}", m.group(2).strip())[0].replace("(anonymous namespace)", "{anon}")
    name = re.sub(r"\(.*", "", name).strip().replace("{anon}", "(anonymous namespace)")
    if name.startswith("std::_Function_handler"): name = "render: the tile loop"
    rows.append(f"{m.group(1)}\t{name}")
print("\n".join(rows[:12]))' > "$work/$name.$which.txt"
  done
  echo "### $name ($args)"
  echo
  echo "| at $( [[ -n ${BASE:-} ]] && echo "$BASE" || echo base) | % | now | % |"
  echo "|---|---|---|---|"
  python3 - "$work/$name.base.txt" "$work/$name.now.txt" <<'PY'
import itertools, sys
rows = [open(f).read().splitlines() for f in sys.argv[1:3]]
for a, b in itertools.zip_longest(*rows, fillvalue="\t"):
    (pa, na), (pb, nb) = a.split("\t"), b.split("\t")
    print(f"| {na} | {pa} | {nb} | {pb} |")
PY
  echo
done
