#!/usr/bin/env bash
# Kousen's path tracer against Blender Cycles 3.4 (Debian's blender, CPU) on the Cornell box
# (scenes/cornell-box-path.json; bench/cycles/cornell_box.py builds the same scene in Blender),
# 512², 2 threads, box filter, no denoising, no adaptive sampling, no clamping, the same
# path length (Kousen's max_depth 16 = Cycles' 15 bounces: Cycles counts bounces after the
# first hit). For each renderer and sample count: the render's wall time (excluding process
# start-up) and the RMSE against a high-spp Kousen reference. Writes a markdown table and
# the fitted comparison to stdout.
#   REF_SPP=2048 KOUSEN_SPP="16 32 64 128 256" CYCLES_SPP="16 32 64 128 256 320" ./bench/cycles_compare.sh
set -euo pipefail
cd "$(dirname "$0")/.."
ref_spp=${REF_SPP:-2048}
kousen_spp=$(echo ${KOUSEN_SPP:-16 32 64 128 256})  # echo: one space between entries
cycles_spp=$(echo ${CYCLES_SPP:-16 32 64 128 256 320})
./scripts/setup.sh --bench >&2
./scripts/build.sh >&2
work=${WORK:-$(mktemp -d)}
scene=scenes/cornell-box-path.json
obj=$PWD/scenes/models/cornell_box_path.obj

kousen() {  # spp seed out -> seconds
  ./build/kousen render "$scene" --threads 2 --spp "$1" --seed "$2" -o "$3" 2>&1 |
    sed -n 's/.* in \([0-9.]*\) s:.*/\1/p'
}
cycles() {  # spp seed out -> seconds
  blender -b --factory-startup -P bench/cycles/cornell_box.py -- "$obj" "$1" "$2" 15 "$3" 2>/dev/null |
    python3 -c 'import json,sys; print([json.loads(l) for l in sys.stdin if l.startswith("{")][0]["render_s"])'
}
rmse() { ./build/kousen compare "$1" "$2" | python3 -c 'import json,sys; print(json.load(sys.stdin)["rmse"])'; }

[[ -f $work/ref.exr ]] || kousen "$ref_spp" 1000 "$work/ref.exr" >/dev/null
# The reference's own noise, from two independent 64-spp renders, scaled to its sample count.
kousen 64 2001 "$work/noise-a.exr" >/dev/null
kousen 64 2002 "$work/noise-b.exr" >/dev/null
noise64=$(rmse "$work/noise-a.exr" "$work/noise-b.exr")
# Whether the two renderers compute the same image: a high-spp Cycles render against it.
cycles_ref_s=$(cycles 1024 1000 "$work/cycles-ref.exr")

echo "| renderer | spp | render s | RMSE vs reference | RMSE, reference noise removed |"
echo "|---|---|---|---|---|"
rows=()
# Interleaved, sample count by sample count, so that the shared machine's slower and faster
# minutes fall on both renderers alike.
for spp in $(printf '%s\n' $kousen_spp $cycles_spp | sort -nu); do
  if [[ " $kousen_spp " == *" $spp "* ]]; then
    s=$(kousen "$spp" 7 "$work/k$spp.exr")
    rows+=("kousen $spp $s $(rmse "$work/k$spp.exr" "$work/ref.exr")")
  fi
  if [[ " $cycles_spp " == *" $spp "* ]]; then
    s=$(cycles "$spp" 7 "$work/c$spp.exr")
    rows+=("cycles $spp $s $(rmse "$work/c$spp.exr" "$work/ref.exr")")
  fi
done
printf '%s\n' "${rows[@]}" | python3 -c '
import math, sys
ref_spp, noise64, cycles_ref_rmse, cycles_ref_s = float(sys.argv[1]), float(sys.argv[2]), float(sys.argv[3]), float(sys.argv[4])
ref_var = noise64 ** 2 / 2 * 64 / ref_spp
fit, points = {}, {}
for line in sorted(sys.stdin, key=lambda l: (l.split()[0] != "kousen", int(l.split()[1]))):
    r, spp, s, e = line.split()
    s, e = float(s), float(e)
    clean = math.sqrt(max(0.0, e * e - ref_var))
    print(f"| {r} | {spp} | {s:.2f} | {e:.5f} | {clean:.5f} |")
    fit.setdefault(r, []).append(clean * math.sqrt(s))  # RMSE ~ c / sqrt(time)
    points.setdefault(r, []).append((s, clean))
def time_at(r, rmse):  # log-log interpolation between the measured points that bracket rmse
    p = sorted(points[r])
    for (t0, e0), (t1, e1) in zip(p, p[1:]):
        if 0 < e1 < e0 and e1 <= rmse <= e0:
            return t0 * (t1 / t0) ** (math.log(e0 / rmse) / math.log(e0 / e1))
    return float("nan")
c = {r: sum(v) / len(v) for r, v in fit.items()}
ck, cc = c["kousen"], c["cycles"]
target = cc / math.sqrt(60)
t_k = (ck / target) ** 2
print()
print(f"Reference: Kousen {ref_spp:.0f} spp, its own noise {math.sqrt(ref_var):.5f} RMSE (removed in the last column).")
print(f"Cycles 1024 spp ({cycles_ref_s:.1f} s) against the Kousen reference: RMSE {cycles_ref_rmse:.5f} "
      f"(both references noisy: expected about {math.sqrt(ref_var + noise64 ** 2 / 2 * 64 / 1024):.5f} if they agree)")
print(f"Fitted RMSE*sqrt(seconds): Kousen {ck:.5f}, Cycles {cc:.5f}")
print(f"Cycles reaches RMSE {target:.5f} in 60 s; Kousen reaches it in {t_k:.1f} s ({t_k / 60:.2f}x Cycles time; goal <= 0.5)")
e60 = next((e0 * (e1 / e0) ** (math.log(60 / t0) / math.log(t1 / t0))
            for (t0, e0), (t1, e1) in zip(sorted(points["cycles"]), sorted(points["cycles"])[1:])
            if 0 < t0 < t1 and e0 > 0 and e1 > 0 and t0 <= 60 <= t1), float("nan"))
tk = time_at("kousen", e60)
print(f"Without the fit, between measured points: Cycles at 60 s RMSE {e60:.5f}; Kousen reaches it in {tk:.1f} s ({tk / 60:.2f}x)")
' "$ref_spp" "$noise64" "$(rmse "$work/cycles-ref.exr" "$work/ref.exr")" "$cycles_ref_s"
