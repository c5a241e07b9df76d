#!/usr/bin/env bash
# Configures and builds lidar-refine into BUILD_DIR (default: build). Extra arguments go to cmake.
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=${BUILD_DIR:-build}
jobs=${JOBS:-$(nproc)}
cmake -S . -B "$build_dir" -DPython3_EXECUTABLE="$(command -v python3)" "$@" >/dev/null
cmake --build "$build_dir" -j "$jobs"
