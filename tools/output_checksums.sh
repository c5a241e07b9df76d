#!/usr/bin/env bash
# The outputs of the README's commands on the paper's scenes and the real samples, with their
# sha256, so that a refactoring can show that it changed no output byte: run it with the binary
# before and after the change and diff the two lists.
# usage: tools/output_checksums.sh BINARY OUT_DIR [DATA_DIR]  (writes OUT_DIR/checksums.sha256)
set -euo pipefail
bin=$(realpath "$1")
out=$2
data=$(realpath "${3:-$(dirname "$0")/../../shared/data/real}")
mkdir -p "$out"
cd "$out"
export SOURCE_DATE_EPOCH=1700000000
for s in square-hole two-blocks wedge nonuniform-plane gable plane; do
    "$bin" synth "$s" "$s.ply" --noise 0.25 --seed 3 >/dev/null
    "$bin" refine "$s.ply" "$s.smooth.ply" --steps smooth --backend serial --quiet
    "$bin" refine "$s.ply" "$s.all.ply" --backend serial --quiet
    "$bin" refine "$s.ply" "$s.ocl.ply" --backend opencl --quiet
    "$bin" refine "$s.ply" "$s.ups.ply" --steps upsample,enhance --backend serial --quiet
    "$bin" eval "$s" "$s.all.ply" --noise 0.25 --seed 3 >"$s.eval.json"
done
"$bin" synth two-blocks demo.las --sampling scanlines --noise 0.05 --seed 7 \
    --offset 500000 4000000 0 >/dev/null
"$bin" refine demo.las demo_refined.las --quiet
for f in delft_ahn3_crop fusa_lastools house_lastools zurich_lastools; do
    "$bin" info "$data/$f.las" >"$f.info.txt" 2>&1
    "$bin" convert "$data/$f.las" "$f.ply" >/dev/null
    "$bin" refine "$data/$f.las" "$f.refined.las" --quiet --las-1.4
done
"$bin" refine "$data/buildings/house_1.xyz" house_1.out.xyz --quiet
"$bin" refine "$data/buildings/zurich_1.xyz" zurich_1.smooth.ply --steps smooth --quiet
sha256sum -- *.ply *.las *.xyz *.json *.txt | sort -k2 >checksums.sha256
echo "output_checksums: $(wc -l <checksums.sha256) files -> $(pwd)/checksums.sha256"
