#!/usr/bin/env bash
# Quick start: installs what is missing, builds the tool, generates the bundled default input
# (a synthetic two-block building scanned in aerial scan lines, with noise) and refines it.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/install-deps.sh
# Only the tool: tools/test.sh turns the tests back on in the same build/ when it runs.
BUILD_DIR=build bash tools/build.sh -DLIDAR_REFINE_BUILD_TESTS=OFF -DLIDAR_REFINE_BUILD_BENCHMARKS=OFF \
    -DLIDAR_REFINE_BUILD_TOOLS=OFF >/dev/null
mkdir -p demo
tool=build/lidar-refine
"$tool" synth two-blocks demo/building.las --sampling scanlines --noise 0.05 --seed 7 \
    --offset 500000 4000000 0
"$tool" refine demo/building.las demo/building_refined.las --report demo/report.json
echo "demo: refined cloud: $(pwd)/demo/building_refined.las (report: demo/report.json)"
