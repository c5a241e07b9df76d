#!/usr/bin/env bash
# Fuzzes the LAS, PLY and XYZ readers and refine on tiny clouds with libFuzzer (clang,
# AddressSanitizer and UndefinedBehaviorSanitizer; the serial library alone) into build-fuzz,
# each target for FUZZ_SECONDS (default 45), seeded from the real samples (tools/fuzz_seeds.py)
# and from the kept inputs of tests/fuzz/regressions/. Fails when a target finds a crash, a leak,
# a hang (-timeout) or a blow-up (-rss_limit_mb); the input is left in
# build-fuzz/findings/TARGET/: fix the bug, then keep the input in tests/fuzz/regressions/TARGET/.
# FUZZ_SEED (default 1) seeds libFuzzer, so a run can be repeated.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/install-deps.sh
seconds=${FUZZ_SECONDS:-45}
data=${LIDAR_REFINE_DATA_DIR:-$(cd .. && pwd)/shared/data/real}
CC=clang CXX=clang++ BUILD_DIR=build-fuzz bash tools/build.sh -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DLIDAR_REFINE_WITH_OPENCL=OFF -DLIDAR_REFINE_BUILD_TESTS=OFF \
    -DLIDAR_REFINE_BUILD_BENCHMARKS=OFF -DLIDAR_REFINE_BUILD_TOOLS=OFF \
    -DLIDAR_REFINE_BUILD_FUZZERS=ON -DLIDAR_REFINE_SANITIZER=address,undefined
rm -rf build-fuzz/seeds build-fuzz/findings
python3 tools/fuzz_seeds.py "$data" build-fuzz/seeds
status=0
for target in las ply xyz refine; do
    corpus=build-fuzz/corpus/$target
    mkdir -p "$corpus" "build-fuzz/findings/$target"
    echo "fuzz: $target for ${seconds} s"
    if ! ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
        "build-fuzz/tests/fuzz/fuzz_$target" -max_total_time="$seconds" -timeout=20 \
        -rss_limit_mb=2048 -max_len=65536 -seed="${FUZZ_SEED:-1}" -print_final_stats=1 \
        -artifact_prefix="build-fuzz/findings/$target/" "$corpus" \
        "build-fuzz/seeds/$target" "tests/fuzz/regressions/$target" >"build-fuzz/$target.log" 2>&1; then
        echo "fuzz: $target found a problem (build-fuzz/$target.log):"
        tail -40 "build-fuzz/$target.log"
        status=1
    else
        grep -E "stat::number_of_executed_units|cov:" "build-fuzz/$target.log" | tail -2
    fi
done
exit "$status"
