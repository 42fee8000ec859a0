#!/usr/bin/env bash
# Runs one hbac-cli sweep as a Slurm job array, one shard per array task, then merges the shards.
#   sbatch --array=1-8 packaging/slurm-sweep.sh presets/ri-indirect.json 1-400 "--grid ri.k1=0.2,0.35,0.5"
# and, when the array has finished (or with --dependency=afterok:<jobid> as a second job):
#   build/app/hbac-cli merge sweep-shards/shard-*.json --out sweep.json
#SBATCH --job-name=hbac-sweep
#SBATCH --cpus-per-task=2
#SBATCH --output=sweep-shards/slurm-%A_%a.out
set -euo pipefail
preset=$1 seeds=$2 extra=${3:-}
n=${SLURM_ARRAY_TASK_COUNT:?run this with sbatch --array=1-N}
i=${SLURM_ARRAY_TASK_ID:?}
mkdir -p sweep-shards
# shellcheck disable=SC2086
build/app/hbac-cli sweep --preset "$preset" --seeds "$seeds" $extra \
  --jobs "${SLURM_CPUS_PER_TASK:-1}" --shard "$i/$n" --out "sweep-shards/shard-$i.json" > /dev/null
