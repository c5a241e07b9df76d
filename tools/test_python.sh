#!/usr/bin/env bash
# Builds the Python package (python/) into a fresh virtual environment with pip, as a user
# installs it, and runs its pytest suite. The suite compares with the C++ command line of
# build/ (tools/build.sh builds it when it is missing). VENV (default build-python/venv) is
# where the environment goes.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/install-deps.sh
venv=${VENV:-build-python/venv}
[ -x build/lidar-refine ] || BUILD_DIR=build bash tools/build.sh
rm -rf "$venv"
python3 -m venv "$venv"
venv=$(cd "$venv" && pwd)
"$venv/bin/python" -m pip install --quiet --upgrade pip
"$venv/bin/python" -m pip install --quiet "./python[test]"
cd python/tests
"$venv/bin/python" -m pytest -q
