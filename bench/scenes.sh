#!/usr/bin/env bash
# Whole renders against the peers, each measured side by side with its peer in one run (A B A B
# ..., REPS times, medians and ratios), on this 2-core machine with 2 threads:
#   pov     POV-Ray 3.7 on ../shared/scenes/pov-lecture, 1280 × 720: one ray a pixel, every
#           pixel supersampled (+AM1 +A0.0 +R3 -J, 10 rays) against 10 spp, and focal blur (37
#           samples) against Kousen's thin lens at 37 spp; whole process and render time.
#   rtiow   "Ray Tracing in One Weekend"'s final scene (../shared/scenes/rtiow): at 500 spp,
#           seconds and Mrays/s; and at RTIOW_SPP (default 16) against the commit BASE
#           (default 198f35c, where issue #22 started), built side by side in build-scenes/.
#   cycles  Blender Cycles 3.4 on the Cornell box, the bunny and dragon under the HDR sky
#           (bench/scenes/bunny-dragon-env.json) and Veach's MIS scene: the time Kousen takes to
#           reach the RMSE Cycles reaches in 60 s, both against a high-spp Kousen reference
#           (bench/cycles_scene.sh).
# Prints markdown tables; the images and logs stay in WORK (default a temporary folder).
#   REPS=5 ./bench/scenes.sh [pov] [rtiow] [cycles]
set -euo pipefail
cd "$(dirname "$0")/.."
reps=${REPS:-5}
parts=${*:-pov rtiow cycles}
shared=../shared/scenes
[[ -d $shared ]] || { echo "scenes.sh: needs ../shared/scenes" >&2; exit 1; }
./scripts/setup.sh --bench >&2
./scripts/build.sh >&2
work=${WORK:-$(mktemp -d)}
mkdir -p "$work"
echo "scenes.sh: images and logs in $work" >&2
now() { date +%s.%N; }
elapsed() { echo "$(now) - $1" | bc; }

pov_part() {
  local dir=$shared/pov-lecture
  # Kousen's focal-blur variant of the lecture scene: POV-Ray's lens is a disc of radius
  # aperture/4 (its samples lie within ±½ of a radius of aperture/2: tracepixel.cpp), focused
  # on the plane through focal_point across the view (x negated, as lecture.json is).
  python3 - "$dir" "$work" <<'PY'
import json, math, os, sys
dir, work = sys.argv[1:3]
s = json.load(open(f"{dir}/lecture.json"))
for o in s["objects"]:
    if "file" in o:
        o["file"] = os.path.abspath(f"{dir}/{o['file']}")
json.dump(s, open(f"{work}/lecture.json", "w"))
c = s["camera"]
view = [a - b for a, b in zip(c["look_at"], c["eye"])]
n = math.sqrt(sum(v * v for v in view))
focal = [-0.0, 0.476712, 3.10485]
c["focus_distance"] = sum((f - e) * v / n for f, e, v in zip(focal, c["eye"], view))
c["aperture"] = 0.8 / 4
json.dump(s, open(f"{work}/lecture-focal.json", "w"))
PY
  local -A povArgs=([1]="-A" [10]="+AM1 +A0.0 +R3 -J" [focal]="-A Declare=FOCAL=1")
  local -A kousenArgs=([1]="$work/lecture.json --spp 1" [10]="$work/lecture.json --spp 10"
                       [focal]="$work/lecture-focal.json --spp 37")
  for ((i = 0; i < reps; ++i)); do
    for v in 1 10 focal; do
      local s
      s=$(now)
      (cd "$dir" && povray lecture.pov +W1280 +H720 +WT2 -D -V +FN ${povArgs[$v]} \
        +O"$work/pov-$v.png") 2> "$work/pov-$v-$i.log" > /dev/null
      elapsed "$s" > "$work/pov-$v-$i.wall"
      s=$(now)
      # shellcheck disable=SC2086
      ./build/kousen render ${kousenArgs[$v]} --threads 2 -q -o "$work/kousen-$v.png" \
        --stats "$work/kousen-$v-$i.json"
      elapsed "$s" > "$work/kousen-$v-$i.wall"
    done
  done
  python3 - "$work" "$reps" <<'PY'
import json, re, statistics, sys
work, reps = sys.argv[1], int(sys.argv[2])
med = statistics.median
def pov_render(v, i):
    log = open(f"{work}/pov-{v}-{i}.log").read()
    return float(re.search(r"Trace Time:.*\(([0-9.]+) seconds\)", log).group(1))
names = {"1": "1 ray a pixel", "10": "10 rays a pixel (+AM1 +A0.0 +R3 / 10 spp)",
         "focal": "focal blur (37 samples / 37 spp)"}
goal = {"1": 10, "10": 10, "focal": 5}
print("| POV-Ray lecture scene, 1280 × 720, 2 threads | POV-Ray whole | Kousen whole | ratio | "
      "POV-Ray render | Kousen render | ratio | Kousen Mrays/s | goal (whole) |")
print("|---|---|---|---|---|---|---|---|---|")
for v in ("1", "10", "focal"):
    pw = med(float(open(f"{work}/pov-{v}-{i}.wall").read()) for i in range(reps))
    kw = med(float(open(f"{work}/kousen-{v}-{i}.wall").read()) for i in range(reps))
    pr = med(pov_render(v, i) for i in range(reps))
    stats = [json.load(open(f"{work}/kousen-{v}-{i}.json")) for i in range(reps)]
    kr = med(s["wall_s"] for s in stats)
    mr = med(s["mrays_per_s"] for s in stats)
    met = "met" if pw / kw >= goal[v] else "NOT met"
    print(f"| {names[v]} | {pw:.2f} s | {kw:.3f} s | {pw / kw:.1f}× | {pr:.3f} s | {kr:.3f} s | "
          f"{pr / kr:.1f}× | {mr:.1f} | ≥ {goal[v]}×: {met} |")
print(f"\n(medians of {reps}, POV-Ray and Kousen alternating; render: POV-Ray's \"Trace Time\", "
      "Kousen's --stats wall_s)")
PY
}

rtiow_part() {
  local base=${BASE:-198f35c} spp=${RTIOW_SPP:-16} scene=$shared/rtiow/rtiow.json
  local src=build-scenes/base-src
  if [[ ! -x $src/build/kousen || $(git -C "$src" rev-parse HEAD 2>/dev/null) != $(git rev-parse "$base") ]]; then
    rm -rf "$src"
    git worktree prune
    git worktree add --detach "$src" "$base" >&2
    (cd "$src" && KOUSEN_TARGET=kousen ./scripts/build.sh -DKOUSEN_BUILD_TESTS=OFF \
      -DKOUSEN_BUILD_BENCH=OFF >&2)
  fi
  ./build/kousen render "$scene" --threads 2 -q -o "$work/rtiow-500.exr" --stats "$work/rtiow-500.json"
  for ((i = 0; i < reps; ++i)); do
    "$src/build/kousen" render "$scene" --threads 2 --spp "$spp" -q -o "$work/rtiow-base.exr" \
      --stats "$work/rtiow-base-$i.json"
    ./build/kousen render "$scene" --threads 2 --spp "$spp" -q -o "$work/rtiow-now.exr" \
      --stats "$work/rtiow-now-$i.json"
  done
  python3 - "$work" "$reps" "$spp" "$base" <<'PY'
import json, statistics, sys
work, reps, spp, base = sys.argv[1], int(sys.argv[2]), sys.argv[3], sys.argv[4]
med = statistics.median
full = json.load(open(f"{work}/rtiow-500.json"))
b = [json.load(open(f"{work}/rtiow-base-{i}.json")) for i in range(reps)]
n = [json.load(open(f"{work}/rtiow-now-{i}.json")) for i in range(reps)]
bs, ns = med(s["wall_s"] for s in b), med(s["wall_s"] for s in n)
ratio = bs / ns
print("| RTiOW final scene, 1200 × 675, path length 50, 2 threads | seconds | Mrays/s |")
print("|---|---|---|")
print(f"| Kousen, 500 spp | {full['wall_s']:.1f} | {full['mrays_per_s']:.2f} |")
print(f"| {base} (issue start), {spp} spp | {bs:.2f} | {med(s['mrays_per_s'] for s in b):.2f} |")
print(f"| Kousen, {spp} spp | {ns:.2f} | {med(s['mrays_per_s'] for s in n):.2f} |")
print(f"\nSpeed-up over {base} at {spp} spp: {ratio:.2f}× (median of {reps}, alternating); "
      f"500 spp at {base}'s speed would take about {full['wall_s'] * ratio:.0f} s. "
      f"Goal ≥ 8×: {'met' if ratio >= 8 else 'NOT met'}.")
PY
}

for part in $parts; do
  case $part in
    pov) pov_part ;;
    rtiow) rtiow_part ;;
    cycles) ./bench/cycles_scene.sh all ;;
    *) echo "scenes.sh: unknown part '$part' (pov, rtiow, cycles)" >&2; exit 2 ;;
  esac
  echo
done
