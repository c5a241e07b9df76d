#!/usr/bin/env bash
# One Slurm array task per tile of a manifest written by `lidar-refine tile`; the manifest's
# folder must be on a filesystem every node sees. Submit (docs/scaling.md, "Slurm"):
#   n=$(python3 -c "import json,sys; print(len(json.load(open(sys.argv[1]))['tiles']))" work/manifest.json)
#   job=$(sbatch --parsable --array=0-$((n - 1)) tools/slurm_tiles.sbatch work/manifest.json)
#   sbatch --dependency=afterok:$job --wrap "lidar-refine merge work/manifest.json refined.las"
# A task whose tile is refined already (a resubmitted array) finds its output and skips it.
#SBATCH --job-name=lidar-refine-tile
#SBATCH --cpus-per-task=4
#SBATCH --mem=4G
#SBATCH --time=01:00:00
#SBATCH --output=lidar-refine-tile-%A_%a.log
set -euo pipefail
manifest=${1:?usage: sbatch --array=0-N tools/slurm_tiles.sbatch MANIFEST}
index=${SLURM_ARRAY_TASK_ID:?not an array task}
name=$(python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['tiles'][int(sys.argv[2])]['name'])" \
    "$manifest" "$index")
export LIDAR_REFINE_THREADS=${SLURM_CPUS_PER_TASK:-1}
exec "${LIDAR_REFINE:-lidar-refine}" refine --manifest "$manifest" --tile "$name" --skip-existing --quiet
