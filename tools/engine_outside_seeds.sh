#!/usr/bin/env bash
# The engine's points outside the true outline against the reference's, over seeds: the default
# refine of each noisy scan-line scene of tools/engine_outcome_table.sh on both backends, for
# seeds 1..N, scored by `eval`. One seed's difference is as often positive as negative; the
# mean over seeds says whether the engine puts more points outside. Markdown on stdout.
# usage: tools/engine_outside_seeds.sh BINARY OUT_DIR [SEEDS (default 5)]
set -euo pipefail
bin=$(realpath "$1")
out=$2
seeds=${3:-5}
mkdir -p "$out"
cd "$out"
scenes=(two-blocks square-hole wedge nonuniform-plane gable plane hip l-shape round)
options=(--sampling scanlines --noise 0.05 --holes 2)
for scene in "${scenes[@]}"; do
    for seed in $(seq 1 "$seeds"); do
        "$bin" synth "$scene" in.ply --quiet "${options[@]}" --seed "$seed"
        for backend in serial opencl; do
            "$bin" refine in.ply "$backend.ply" --backend "$backend" --quiet
            "$bin" eval "$scene" "$backend.ply" "${options[@]}" --seed "$seed" \
                >"$scene.$seed.$backend.json"
        done
    done
done
python3 - "$seeds" "${scenes[@]}" <<'PY'
import json, sys
seeds, scenes = int(sys.argv[1]), sys.argv[2:]
print("| scene | outside, serial (%) | outside, OpenCL (%) | OpenCL - serial per seed (points) |")
print("|---|---|---|---|")
for scene in scenes:
    runs = {b: [json.load(open(f"{scene}.{k}.{b}.json")) for k in range(1, seeds + 1)]
            for b in ("serial", "opencl")}
    share = {b: [100 * r["outside_fraction"] for r in runs[b]] for b in runs}
    diffs = " ".join(f"{o - s:+.2f}" for s, o in zip(share["serial"], share["opencl"]))
    print(f"| {scene} | {sum(share['serial']) / seeds:.2f} | "
          f"{sum(share['opencl']) / seeds:.2f} | {diffs} |")
PY
