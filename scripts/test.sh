#!/usr/bin/env bash
# Quickstart 2: install what is needed, build (warnings are errors), and run the whole test suite.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/setup.sh
./scripts/build.sh -DKOUSEN_WERROR=ON
ctest --test-dir "${KOUSEN_BUILD_DIR:-build}" --output-on-failure -j "$(nproc)"
