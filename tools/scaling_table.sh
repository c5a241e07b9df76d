#!/usr/bin/env bash
# The measurements of docs/scaling.md, "Measured: 1M, 4M and 10M points": generated cities of
# POINTS (default 1000000 4000000 10000000), each tiled (`tile`) and refined whole through
# tiles (`refine --tiled`), and the untiled `refine` of the 1M and 4M cities beside them, with
# seconds and peak memory (/usr/bin/time). Run on an otherwise idle machine; the cities and
# outputs go to OUT_DIR (several GB for 10M points).
# usage: tools/scaling_table.sh BINARY OUT_DIR [POINTS...]
set -euo pipefail
bin=$(realpath "$1")
out=$2
shift 2
sizes=("$@")
[ "${#sizes[@]}" -gt 0 ] || sizes=(1000000 4000000 10000000)
mkdir -p "$out"
cd "$out"
measure() { /usr/bin/time -f "%e s, %M KiB" "$@" 2>&1 >/dev/null | tail -1; }
printf "| points | command | seconds, peak |\n|---|---|---|\n"
for n in "${sizes[@]}"; do
    [ -f "city_$n.las" ] || "$bin" synth tile "city_$n.las" --points "$n" --sampling scanlines \
        --noise 0.25 --seed 1 --quiet
    rm -rf "tiles_$n" "work_$n"
    printf "| %s | tile | %s |\n" "$n" "$(measure "$bin" tile "city_$n.las" --output-dir "tiles_$n")"
    printf "| %s | refine --tiled | %s |\n" "$n" "$(measure "$bin" refine "city_$n.las" \
        "tiled_$n.las" --tiled --quiet --work-dir "work_$n")"
    if [ "$n" -le 4000000 ]; then
        printf "| %s | refine (untiled) | %s |\n" "$n" "$(measure "$bin" refine "city_$n.las" \
            "whole_$n.las" --quiet)"
    fi
    rm -rf "tiles_$n" "tiled_$n.las" "whole_$n.las"
done
