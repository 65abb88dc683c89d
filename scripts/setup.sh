#!/usr/bin/env bash
# Installs the Debian 12 packages Kousen needs to build and test; with --bench also the
# reference renderers the benchmarks compare against (POV-Ray, Embree, Blender Cycles) and
# Valgrind (bench/instruction_counts.sh).
# Idempotent: it only calls apt-get when a package is missing. Run as root (or with sudo).
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config git
  libgtest-dev libgmock-dev libbenchmark-dev
  nlohmann-json3-dev libtinyobjloader-dev libtinygltf-dev libcli11-dev libfmt-dev
  libtbb-dev libopenexr-dev libpng-dev libjpeg-dev libpugixml-dev
  libopenmpi-dev openmpi-bin  # mpirun -np N kousen render (docs/distributed.md)
  pybind11-dev python3-dev python3-numpy python3-pytest  # import kousen (docs/python.md)
  python3-matplotlib  # examples/python/figure.py, run by the tests
  colord-data  # the CIE 1931 colour-matching functions (cmake/cie1931.cmake)
  clang-format
  clang libclang-rt-14-dev  # libFuzzer for scripts/fuzz.sh (part of CI)
)
if [[ ${1:-} == --bench ]]; then
  packages+=(povray python3 libembree-dev time bc blender valgrind)
fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if ((${#missing[@]} == 0)); then
  echo "setup: all ${#packages[@]} packages present"
  exit 0
fi

sudo=""
if [[ $(id -u) -ne 0 ]]; then
  command -v sudo >/dev/null || { echo "setup: need root (or sudo) to install: ${missing[*]}" >&2; exit 1; }
  sudo="sudo"
fi
echo "setup: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq
$sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
