#!/usr/bin/env bash
# Renders every scene under scenes/ (and ../shared/scenes when present) with two kousen binaries
# and compares the images byte for byte: the check that a refactoring changed no image.
# Usage: bench/same_images.sh BEFORE_BINARY [AFTER_BINARY]   (SIZE=96 SPP=4 by default)
set -euo pipefail
cd "$(dirname "$0")/.."
before=${1:?usage: same_images.sh BEFORE_BINARY [AFTER_BINARY]}
after=${2:-build/kousen}
size=${SIZE:-96}
spp=${SPP:-4}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
scenes=$(find scenes -name '*.json' -o -name '*.pbrt' -o -name '*.xml' | sort)
if [[ -d ../shared/scenes ]]; then
  scenes+=" $(find ../shared/scenes -name '*.json' | sort)"
fi
same=0
differ=0
for scene in $scenes; do
  name=$(echo "$scene" | tr '/.' '__')
  for side in before after; do
    bin=$before
    [[ $side == after ]] && bin=$after
    "$bin" render "$scene" -q --width "$size" --height "$size" --spp "$spp" --threads 2 \
      -o "$out/$name.$side.pfm" 2>"$out/$name.$side.err" || echo "exit $? " >>"$out/$name.$side.err"
  done
  # Scenes that are only parts of others (pbrt includes) fail alike on both sides.
  if cmp -s "$out/$name.before.err" "$out/$name.after.err" &&
    { [[ ! -e $out/$name.before.pfm && ! -e $out/$name.after.pfm ]] ||
      cmp -s "$out/$name.before.pfm" "$out/$name.after.pfm"; }; then
    same=$((same + 1))
  else
    differ=$((differ + 1))
    echo "DIFFERENT: $scene"
    diff "$out/$name.before.err" "$out/$name.after.err" || true
  fi
done
echo "$same scenes identical, $differ different"
[[ $differ == 0 ]]
