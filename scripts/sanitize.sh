#!/usr/bin/env bash
# The test suite under sanitizers: AddressSanitizer + UndefinedBehaviorSanitizer over all of
# it, ThreadSanitizer over the tests that run threads (whose parallel loops then use
# std::thread: see src/kousen/util/parallel.h). Separate build folders; part of CI.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/setup.sh
KOUSEN_BUILD_DIR=build-asan ./scripts/build.sh -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DKOUSEN_SANITIZE=address,undefined -DKOUSEN_BUILD_BENCH=OFF -DKOUSEN_WERROR=ON
ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
  ctest --test-dir build-asan --output-on-failure -j "$(nproc)" -E '^Mpi\.'
# Open MPI's own allocations outlive MPI_Finalize: the ranks' leak check would fail on them.
ASAN_OPTIONS=detect_leaks=0 UBSAN_OPTIONS=print_stacktrace=1 \
  ctest --test-dir build-asan --output-on-failure -R '^Mpi\.'

KOUSEN_BUILD_DIR=build-tsan ./scripts/build.sh -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DKOUSEN_SANITIZE=thread -DKOUSEN_BUILD_BENCH=OFF -DKOUSEN_WERROR=ON
# Not the MPI tests: Open MPI's own locking is not TSan-clean (lock-order reports inside its
# TCP transport).
TSAN_OPTIONS=halt_on_error=1 \
  ctest --test-dir build-tsan --output-on-failure -j "$(nproc)" -R 'Render|Cli|RayBatch|ExampleScenes|Metaballs|BvhTree|Adaptive|Denoise|Layers\.Multi' -E '^Mpi\.'
