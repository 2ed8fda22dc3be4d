#!/bin/bash
# Submits ci/slurm/robustness-array.sbatch, waits for it (bounded by GAITGEN_SLURM_WAIT seconds,
# default 600) and merges the shards into OUT/merged.
#   GAITGEN=build/release/bin/gaitgen OUT=/tmp/out [SUITE=...] ci/slurm/run-array.sh
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
gaitgen=${GAITGEN:-gaitgen}
out=${OUT:?set OUT to the output folder}
mkdir -p "$out"
export GAITGEN=$gaitgen OUT=$out SUITE=${SUITE:-}
timeout "${GAITGEN_SLURM_WAIT:-600}" sbatch --wait --chdir "$out" "$here/robustness-array.sbatch"
"$gaitgen" robustness merge "$out"/shard-* --out "$out/merged"
