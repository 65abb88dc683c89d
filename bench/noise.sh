#!/usr/bin/env bash
# Less noise per second (issue #27): on the Cornell box, bench/scenes/bunny-dragon-env.json and
# scenes/materials-path.json, each at its own size, against references of REF_SPP (4096) samples
# a pixel (another seed, kept in OUT/refs and reused): the RMSE and time of
#   (a) fixed spp: 4, 16, 64, 256;
#   (b) adaptive sampling (--noise-threshold THRESHOLD, --min-spp 16, cap 1024), and fixed
#       sampling at the same mean spp;
#   (c) the denoised image at 4, 16 and 64 spp, with the denoiser's own time (--stats
#       denoise_s) and its share of the render's;
# and pictures side by side (noisy 16 spp | denoised 16 spp | reference) with crops in OUT.
#   bench/noise.sh [OUT]   (OUT=bench-noise; REF_SPP=4096 THRESHOLD=0.07 THREADS=2; ONLY=name
#   for one scene: cornell, bunny-dragon, materials)
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-bench-noise}
ref_spp=${REF_SPP:-4096}
threshold=${THRESHOLD:-0.07}
threads=${THREADS:-2}
bin=build/kousen  # and build/python: the pictures use the module (with Debian's python3)
mkdir -p "$out/refs"
scenes=("cornell|scenes/cornell-box-path.json" "bunny-dragon|bench/scenes/bunny-dragon-env.json"
  "materials|scenes/materials-path.json")
stat() { python3 -c "import json; print(json.load(open('$1'))$2)"; }
rmse() { "$bin" compare "$1" "$2" | python3 -c "import json, sys; print(json.load(sys.stdin)['rmse'])"; }
for s in "${scenes[@]}"; do
  IFS='|' read -r name file <<<"$s"
  [[ -n ${ONLY:-} && $ONLY != "$name" ]] && continue
  ref="$out/refs/$name-$ref_spp.exr"
  [[ -f $ref ]] || "$bin" render "$file" --spp "$ref_spp" --seed 1 --threads "$threads" -q -o "$ref"
  echo "## $name ($file; reference $ref_spp spp, seed 1)"
  echo
  echo "| image | mean spp | render s | denoise s | RMSE |"
  echo "|---|---|---|---|---|"
  row() { # label, image, stats
    local den="" spp
    spp=$(stat "$3" "['mean_spp']")
    den=$(python3 -c "import json; d = json.load(open('$3')); print(f\"{d['denoise_s']:.3f} ({100 * d['denoise_s'] / d['wall_s']:.1f} %)\" if 'denoise_s' in d else '')")
    printf "| %s | %.1f | %.2f | %s | %.5f |\n" "$1" "$spp" "$(stat "$3" "['wall_s']")" "$den" \
      "$(rmse "$2" "$ref")"
  }
  for spp in 4 16 64 256; do
    "$bin" render "$file" --spp "$spp" --threads "$threads" -q -o "$out/$name-$spp.exr" \
      --stats "$out/$name-$spp.json"
    row "fixed $spp spp" "$out/$name-$spp.exr" "$out/$name-$spp.json"
  done
  "$bin" render "$file" --spp 1024 --noise-threshold "$threshold" --min-spp 16 --threads "$threads" \
    -q -o "$out/$name-adaptive.exr" --stats "$out/$name-adaptive.json" --layers samples
  mean=$(stat "$out/$name-adaptive.json" "['mean_spp']")
  equal=$(python3 -c "print(round($mean))")
  "$bin" render "$file" --spp "$equal" --threads "$threads" -q -o "$out/$name-equal.exr" \
    --stats "$out/$name-equal.json"
  row "adaptive ($threshold, min 16, cap 1024)" "$out/$name-adaptive.exr" "$out/$name-adaptive.json"
  row "fixed $equal spp (the same mean)" "$out/$name-equal.exr" "$out/$name-equal.json"
  for spp in 4 16 64; do
    "$bin" render "$file" --spp "$spp" --threads "$threads" -q --denoise \
      -o "$out/$name-$spp-denoised.exr" --stats "$out/$name-$spp-denoised.json"
    row "denoised $spp spp" "$out/$name-$spp-denoised.exr" "$out/$name-$spp-denoised.json"
  done
  echo
  /usr/bin/python3 bench/noise_pictures.py "$out/$name-16.exr" "$out/$name-16-denoised.exr" "$ref" \
    "$out/$name-adaptive.exr" "$out/$name"
done
