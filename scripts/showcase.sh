#!/usr/bin/env bash
# Quickstart 1: install what is needed, build, and render the showcase scene to showcase.png.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/setup.sh
KOUSEN_TARGET=kousen ./scripts/build.sh
./build/kousen render scenes/showcase.json -o showcase.png "$@"
echo "showcase: wrote $(pwd)/showcase.png"
