#!/usr/bin/env bash
# Configures and builds Kousen (Release, Ninja) into build/ (or $KOUSEN_BUILD_DIR). Arguments go
# to CMake's configure step; KOUSEN_TARGET=name builds one target only.
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=${KOUSEN_BUILD_DIR:-build}
cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=Release "$@" >/dev/null
cmake --build "$build_dir" --parallel "$(nproc)" ${KOUSEN_TARGET:+--target "$KOUSEN_TARGET"}
