#!/usr/bin/env bash
# Builds the Python package's wheel and sdist into DIST (default build-python/dist). The sdist
# carries a copy of the C++ sources in cpp/ (python/CMakeLists.txt builds from there when it
# exists), so it builds on a machine without this repository.
set -euo pipefail
cd "$(dirname "$0")/.."
dist=${DIST:-build-python/dist}
mkdir -p "$dist"
dist=$(cd "$dist" && pwd)
stage=$(mktemp -d)
trap 'rm -rf "$stage"' EXIT
cp -r python/pyproject.toml python/CMakeLists.txt python/README.md python/src \
    python/lidar_refine python/examples python/tests "$stage/"
mkdir "$stage/cpp"
cp -r CMakeLists.txt cmake host include kernels "$stage/cpp/"
find "$stage" -name __pycache__ -prune -exec rm -rf {} +
python3 -m pip install --quiet build
python3 -m build --outdir "$dist" "$stage"
ls -l "$dist"
