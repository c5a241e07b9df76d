#!/usr/bin/env bash
# The serial-against-OpenCL tables of docs/results.md, "The engine against the reference": the
# default refine of the synthetic scenes (their own sampling, then aerial scan lines with noise
# and two holes) on both backends, scored by `eval` against the analytic truth, and of the 12
# real buildings of the shared data (point counts; they have no truth). Markdown on stdout.
# usage: tools/engine_outcome_table.sh BINARY OUT_DIR [BUILDINGS_DIR]
set -euo pipefail
bin=$(realpath "$1")
out=$2
buildings=${3:-$(dirname "$(realpath "$0")")/../../shared/data/real/buildings}
mkdir -p "$out"
cd "$out"
scenes=(two-blocks square-hole wedge nonuniform-plane gable plane hip l-shape round)
# metric KEY [SCALE FORMAT]: one field of a JSON object on stdin, scaled and formatted.
metric() {
    python3 -c "import json,sys; print(format(json.load(sys.stdin)['$1'] * ${2:-1}, '${3:-}'))"
}
row() {  # scene, label, synth options...
    local scene=$1 label=$2
    shift 2
    "$bin" synth "$scene" in.ply --quiet "$@"
    local cells=()
    for backend in serial opencl; do
        "$bin" refine in.ply "$backend.ply" --backend "$backend" --quiet
        "$bin" eval "$scene" "$backend.ply" "$@" >"$backend.json"
    done
    for field in "point_count 1 d" "uncovered_fraction 100 .2f" "interior_mean 1000 .1f" \
        "spacing_cv 1 .3f" "outside_fraction 100 .2f"; do
        read -r key scale spec <<<"$field"
        cells+=("$(metric "$key" "$scale" "$spec" <serial.json) / $(metric "$key" "$scale" "$spec" <opencl.json)")
    done
    printf "| %s %s | %s |\n" "$scene" "$label" "$(IFS='|'; echo "${cells[*]}" | sed 's/|/ | /g')"
}
printf "| scene | points | uncovered at s (%%) | interior error (mm) | spacing CV | outside the outline (%%) |\n"
printf "|---|---|---|---|---|---|\n"
for scene in "${scenes[@]}"; do row "$scene" "(own sampling)"; done
for scene in "${scenes[@]}"; do
    row "$scene" "(scan lines, noise 0.05 m, 2 holes)" --sampling scanlines --noise 0.05 --holes 2
done
printf "\n| building | points, serial | points, OpenCL | difference |\n|---|---|---|---|\n"
for file in "$buildings"/*.xyz; do
    name=$(basename "$file" .xyz)
    counts=()
    for backend in serial opencl; do
        "$bin" refine "$file" "$backend.ply" --backend "$backend" --report "$backend.json" --quiet
        counts+=("$(metric output_points <"$backend.json")")
    done
    printf "| %s | %s | %s | %+.2f%% |\n" "$name" "${counts[0]}" "${counts[1]}" \
        "$(python3 -c "print(100.0 * (${counts[1]} / ${counts[0]} - 1.0))")"
done
