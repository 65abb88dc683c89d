#!/usr/bin/env bash
# Every folder of src/kousen includes only from itself and the folders listed before it
# (docs/architecture.md, "Layers"). Prints each include that points up; exits 1 if any does.
set -euo pipefail
cd "$(dirname "$0")/../src/kousen"
layers=(util math image sampling geometry accel rays camera material light scene render distributed)
status=0
for ((i = 0; i < ${#layers[@]}; ++i)); do
  for ((j = i + 1; j < ${#layers[@]}; ++j)); do
    if grep -rn "#include \"kousen/${layers[j]}/" "${layers[i]}" 2> /dev/null; then status=1; fi
  done
done
for dir in */; do
  dir=${dir%/}
  [[ " ${layers[*]} " == *" $dir "* ]] || { echo "src/kousen/$dir is not in any layer"; status=1; }
done
exit $status
