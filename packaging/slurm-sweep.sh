#!/usr/bin/env bash
# Runs one hbac-cli sweep as a Slurm job array, one shard per array task. From the folder that
# holds presets/ (the source tree, or any folder when the package is installed):
#   sbatch --array=1-8 packaging/slurm-sweep.sh presets/ri-indirect.json 1-400 "--grid ri.k1=0.2,0.35,0.5"
# or one hbac-cli study, its shards the same way (extra study options in the third argument):
#   sbatch --array=1-8 packaging/slurm-sweep.sh --study presets/studies/time-scales.json
# Shard I of N is written to sweep-shards/shard-I.json (the folder is made by the first task to
# start), each task's log to hbac-sweep-JOBID_I.out in the submitting folder. When the array has
# finished (or as a second job, sbatch --dependency=afterok:JOBID), merge the shards into exactly
# what the unsharded sweep prints:
#   hbac-cli merge sweep-shards/shard-*.json --out sweep.json
# hbac-cli is build/app/hbac-cli under the submitting folder if it is there, else the one on PATH
# (the installed package); HBAC_CLI=/path/to/hbac-cli chooses another.
#SBATCH --job-name=hbac-sweep
#SBATCH --cpus-per-task=2
# Slurm opens the log before the script runs, so it goes where the job was submitted from: a
# folder that exists (a log in sweep-shards/ would fail every task of a fresh checkout).
#SBATCH --output=hbac-sweep-%A_%a.out
set -euo pipefail
usage='usage: sbatch --array=1-N slurm-sweep.sh PRESET SEEDS ["SWEEP OPTIONS"] or --study SPEC ["STUDY OPTIONS"]'
first=${1:?$usage}
second=${2:?$usage}
extra=${3:-}
if [ "$first" = --study ]; then
  job=(study --spec "$second")
else
  job=(sweep --preset "$first" --seeds "$second")
fi
n=${SLURM_ARRAY_TASK_COUNT:?run this with sbatch --array=1-N}
i=${SLURM_ARRAY_TASK_ID:?run this with sbatch --array=1-N}
cd "${SLURM_SUBMIT_DIR:-.}"
cli=${HBAC_CLI:-}
if [ -z "$cli" ]; then
  if [ -x build/app/hbac-cli ]; then cli=build/app/hbac-cli
  else cli=$(command -v hbac-cli) || { echo "slurm-sweep: no build/app/hbac-cli here and no hbac-cli on PATH" >&2; exit 2; }
  fi
fi
mkdir -p sweep-shards
# The shard is written whole or not at all (hbac-cli replaces files only once complete).
# shellcheck disable=SC2086 # the extra options are meant to be split into words
"$cli" "${job[@]}" $extra \
  --jobs "${SLURM_CPUS_PER_TASK:-1}" --shard "$i/$n" --out "sweep-shards/shard-$i.json" > /dev/null
