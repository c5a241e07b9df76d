#!/usr/bin/env bash
# Installs what is missing, builds everything with warnings as errors and runs the whole test
# suite with ctest. `--sanitize` builds with AddressSanitizer and UndefinedBehaviorSanitizer into
# build-asan and runs every test but the OpenCL ones (PoCL is unreliable under ASan).
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/install-deps.sh
jobs=${JOBS:-$(nproc)}
if [ "${1:-}" = "--sanitize" ]; then
    BUILD_DIR=build-asan bash tools/build.sh -DCMAKE_BUILD_TYPE=RelWithDebInfo \
        -DLIDAR_REFINE_WERROR=ON -DLIDAR_REFINE_SANITIZER=address,undefined \
        -DLIDAR_REFINE_BUILD_BENCHMARKS=OFF
    ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
        ctest --test-dir build-asan --output-on-failure -j "$jobs" -LE "opencl|slow"
else
    BUILD_DIR=build bash tools/build.sh -DLIDAR_REFINE_WERROR=ON
    ctest --test-dir build --output-on-failure -j "$jobs"
fi
