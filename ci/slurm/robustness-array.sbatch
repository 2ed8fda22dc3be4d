#!/bin/bash
# Runs the robustness suite as a Slurm job array: each task is one shard (the shard index and
# count come from SLURM_ARRAY_TASK_ID / SLURM_ARRAY_TASK_COUNT, which gaitgen reads).
#   GAITGEN=/path/to/gaitgen SUITE=robustness/suites/nightly.yaml OUT=/shared/out \
#     sbatch --wait ci/slurm/robustness-array.sbatch
#   gaitgen robustness merge /shared/out/shard-* --out /shared/out/merged
# OUT must be on a file system every node sees. Change --array to change the shard count.
#SBATCH --job-name=gaitgen-robustness
#SBATCH --array=0-3
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=1
#SBATCH --time=01:00:00
#SBATCH --output=gaitgen-robustness-%A_%a.log
set -euo pipefail
gaitgen=${GAITGEN:-gaitgen}
out=${OUT:?set OUT to the shared output folder}
suite_args=()
if [ -n "${SUITE:-}" ]; then suite_args=(--suite "$SUITE"); fi
exec "$gaitgen" robustness "${suite_args[@]}" --out "$out/shard-$SLURM_ARRAY_TASK_ID" --jobs "${SLURM_CPUS_PER_TASK:-1}" --progress lines
