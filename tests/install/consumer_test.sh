#!/usr/bin/env bash
# Installs the build tree into a fresh prefix, then configures, builds and runs a project that
# knows lidar-refine only through find_package(lidar_refine).
# usage: consumer_test.sh BUILD_DIR CONSUMER_SOURCE WORK_DIR CXX_COMPILER
set -euo pipefail
build_dir=$1 source_dir=$2 work_dir=$3 compiler=$4
rm -rf "$work_dir"
cmake --install "$build_dir" --prefix "$work_dir/prefix" >/dev/null
cmake -S "$source_dir" -B "$work_dir/build" -DCMAKE_PREFIX_PATH="$work_dir/prefix" \
    -DCMAKE_CXX_COMPILER="$compiler" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$work_dir/build" >/dev/null
"$work_dir/build/refine_with_lidar_refine" "$work_dir"
