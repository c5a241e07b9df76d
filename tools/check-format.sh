#!/usr/bin/env bash
# Fails when a tracked C++ or OpenCL source differs from clang-format's output (.clang-format).
set -euo pipefail
cd "$(dirname "$0")/.."
status=0
while IFS= read -r file; do
    if ! clang-format --style=file --assume-filename="${file%.cl}.c" "$file" | cmp -s - "$file"; then
        echo "check-format: $file differs from clang-format's output"
        status=1
    fi
done < <(git ls-files '*.cpp' '*.hpp' '*.h' '*.cl')
[ "$status" -eq 0 ] && echo "check-format: every source is formatted"
exit "$status"
