#!/usr/bin/env bash
# Installs what lidar-refine needs to build and test on Debian 12, skipping what is present.
# Run as root (or with sudo available).
set -euo pipefail

packages=(
    cmake g++ make clang clang-format
    libeigen3-dev libnanoflann-dev
    ocl-icd-opencl-dev opencl-headers opencl-clhpp-headers pocl-opencl-icd clinfo
    libgtest-dev libgmock-dev libbenchmark-dev libpng-dev nlohmann-json3-dev
    python3 python3-pip python3-venv
)

missing=()
for package in "${packages[@]}"; do
    if ! dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed"; then
        missing+=("$package")
    fi
done

if [ "${#missing[@]}" -gt 0 ]; then
    sudo_cmd=()
    [ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
    echo "install-deps: installing ${missing[*]}"
    "${sudo_cmd[@]}" apt-get update -qq
    DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends \
        "${missing[@]}" >/dev/null
fi

# laspy reads our LAS output independently of our own reader in the test suite.
if ! python3 -c "import laspy, numpy" 2>/dev/null; then
    echo "install-deps: installing laspy and numpy for $(command -v python3)"
    python3 -m pip install --quiet laspy numpy 2>/dev/null ||
        python3 -m pip install --quiet --break-system-packages laspy numpy
fi
