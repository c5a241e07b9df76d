#!/usr/bin/env bash
# Installs what is missing, builds everything with warnings as errors and runs the whole test
# suite with ctest. `--sanitize` builds with AddressSanitizer and UndefinedBehaviorSanitizer into
# build-asan and runs every test but the OpenCL ones (PoCL is unreliable under ASan: the opencl
# label, the backend-parametrised stage tests whose instance name says opencl, and the batch test
# that runs two jobs on one PoCL device, where LeakSanitizer's exit-time tracer crashed with
# signal 11 while PoCL's threads ran and turned the run's exit status into 1) and the
# installed-package test. `--without-opencl` builds the serial library alone into
# build-no-opencl (LIDAR_REFINE_WITH_OPENCL=OFF) and runs its suite.
#
# The test and benchmark options are always passed explicitly: build/ is shared with
# tools/demo.sh, which configures it without tests, and a cached OFF must never turn this into a
# run of no test (ctest --no-tests=error makes that an error too).
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/install-deps.sh
jobs=${JOBS:-$(nproc)}
if [ "${1:-}" = "--sanitize" ]; then
    BUILD_DIR=build-asan bash tools/build.sh -DCMAKE_BUILD_TYPE=RelWithDebInfo \
        -DLIDAR_REFINE_WERROR=ON -DLIDAR_REFINE_SANITIZER=address,undefined \
        -DLIDAR_REFINE_BUILD_TESTS=ON -DLIDAR_REFINE_BUILD_BENCHMARKS=OFF \
        -DLIDAR_REFINE_BUILD_TOOLS=OFF
    ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
        ctest --test-dir build-asan --output-on-failure --no-tests=error -j "$jobs" \
        -LE "opencl|slow|install" -E "opencl|TwoJobsShareTheDevice"
elif [ "${1:-}" = "--without-opencl" ]; then
    BUILD_DIR=build-no-opencl bash tools/build.sh -DLIDAR_REFINE_WERROR=ON \
        -DLIDAR_REFINE_WITH_OPENCL=OFF -DLIDAR_REFINE_BUILD_TESTS=ON \
        -DLIDAR_REFINE_BUILD_BENCHMARKS=OFF -DLIDAR_REFINE_BUILD_TOOLS=OFF
    # No device exists in this build, so "OpenCL required" could only fail: the suite checks
    # that --backend opencl is refused with a clear error instead.
    LIDAR_REFINE_REQUIRE_OPENCL=0 ctest --test-dir build-no-opencl --output-on-failure \
        --no-tests=error -j "$jobs"
else
    BUILD_DIR=build bash tools/build.sh -DLIDAR_REFINE_WERROR=ON -DLIDAR_REFINE_BUILD_TESTS=ON \
        -DLIDAR_REFINE_BUILD_BENCHMARKS=ON -DLIDAR_REFINE_BUILD_TOOLS=ON
    ctest --test-dir build --output-on-failure --no-tests=error -j "$jobs"
fi
