#!/usr/bin/env bash
# Builds the libFuzzer targets with clang (AddressSanitizer + UndefinedBehaviorSanitizer) and
# runs each for SECONDS (default 20), seeded from scenes/ and ../shared/data where present.
# A crash leaves its input in build-fuzz/crashes/ and fails the script.
#   ./scripts/fuzz.sh [SECONDS] [TARGET...]     (targets: scene obj ply gltf rays image pbrt mitsuba)
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-20}
shift || true
targets=${*:-scene obj ply gltf rays image pbrt mitsuba}
./scripts/setup.sh
# Without MPI: the readers need none, and so CI builds kousen without Open MPI too.
CC=clang CXX=clang++ KOUSEN_BUILD_DIR=build-fuzz ./scripts/build.sh -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DKOUSEN_FUZZ=ON -DKOUSEN_SANITIZE=address,undefined -DKOUSEN_BUILD_TESTS=OFF -DKOUSEN_BUILD_BENCH=OFF \
  -DKOUSEN_MPI=OFF
mkdir -p build-fuzz/crashes
seed() {  # target -> seed corpus folder
  local dir=build-fuzz/seeds/$1
  mkdir -p "$dir"
  case $1 in
    scene) cp scenes/*.json scenes/lecture/*.json "$dir" ;;
    obj) cp scenes/models/*.obj "$dir"; [[ -d ../shared/data ]] && cp ../shared/data/meshes/suzanne.obj "$dir" || true ;;
    ply) [[ -d ../shared/data ]] && find ../shared/data/bitterli/dining-room/models -name 'Mesh00*.ply' -size -20k -exec cp {} "$dir" \; || true
         printf 'ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n' > "$dir/tri.ply" ;;
    gltf) cp scenes/models/*.gltf "$dir" ;;
    pbrt) cp scenes/pbrt/*.pbrt "$dir" ;;
    mitsuba) cp scenes/mitsuba/*.xml "$dir" ;;
    rays) ./build-fuzz/kousen rays scenes/models/cornell_box.obj --kind primary -n 4 -o "$dir/four.rays" 2>/dev/null || true ;;
    image) printf '\x02PF\n2 1\n-1.0\n' > "$dir/a.pfm"; head -c 24 /dev/zero >> "$dir/a.pfm"
           { printf '\x00'; cat docs/images/01-hitmask.png; } > "$dir/b.png"
           printf '\x03#?RADIANCE\n\n-Y 1 +X 8\n\x02\x02\x00\x08\x88\x40\x88\x40\x88\x40\x88\x80' > "$dir/c.hdr"
           { printf '\x04'; cat tests/bad-inputs/image/truncated.jpg; } > "$dir/d.jpg"
           ./build-fuzz/kousen render scenes/cornell-box-path.json --width 8 --height 8 --spp 2 -q \
             --layers albedo,normal,depth,variance -o "$dir/layers.exr"
           { printf '\x05'; cat "$dir/layers.exr"; } > "$dir/e.exr"; rm "$dir/layers.exr" ;;
  esac
  echo "$dir"
}
status=0
for t in $targets; do
  corpus=build-fuzz/corpus/$t
  mkdir -p "$corpus"
  echo "fuzz: $t for ${seconds}s"
  if ! ./build-fuzz/fuzz/fuzz_$t "$corpus" "$(seed $t)" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
      -max_len=65536 -artifact_prefix=build-fuzz/crashes/$t- -print_final_stats=1 2>build-fuzz/$t.log; then
    echo "fuzz: $t FAILED, see build-fuzz/$t.log and build-fuzz/crashes/" >&2
    tail -30 build-fuzz/$t.log >&2
    status=1
  fi
  grep -E "stat::number_of_executed_units|stat::peak_rss_mb" build-fuzz/$t.log | tr '\n' ' '; echo
done
exit $status
