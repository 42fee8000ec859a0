#!/usr/bin/env bash
# Runs one hbac-cli sweep in N shards with GNU parallel (locally, or on several machines with
# parallel's --sshlogin and a shared folder), then merges them into exactly the result an
# unsharded sweep prints. Extra sweep options follow the seeds (values without spaces):
#   packaging/parallel-sweep.sh 4 presets/table1-case1-indirect-50hz.json 1-300 > sweep.json
#   packaging/parallel-sweep.sh 8 presets/ri-indirect.json 1-40 --grid ri.k1=0.2,0.35 > grid.json
# or one hbac-cli study (its shards, the same way), extra study options after the spec:
#   packaging/parallel-sweep.sh 8 --study presets/studies/time-scales.json > study.json
# hbac-cli is build/app/hbac-cli under the current folder if it is there, else the one on PATH
# (the installed package); HBAC_CLI=/path/to/hbac-cli chooses another.
set -euo pipefail
usage="usage: parallel-sweep.sh N PRESET SEEDS [SWEEP OPTIONS...] or N --study SPEC [STUDY OPTIONS...]"
(($# >= 3)) || { echo "$usage" >&2; exit 2; }
n=$1
if [ "$2" = --study ]; then
  job=(study --spec "$3")
else
  job=(sweep --preset "$2" --seeds "$3")
fi
shift 3
[[ $n =~ ^[1-9][0-9]*$ ]] || { echo "parallel-sweep: N must be a positive integer, not '$n'" >&2; exit 2; }
command -v parallel >/dev/null || { echo "parallel-sweep: GNU parallel is not installed" >&2; exit 2; }
cli=${HBAC_CLI:-}
if [ -z "$cli" ]; then
  if [ -x build/app/hbac-cli ]; then cli=$PWD/build/app/hbac-cli
  else cli=$(command -v hbac-cli) || { echo "parallel-sweep: no build/app/hbac-cli here and no hbac-cli on PATH" >&2; exit 2; }
  fi
fi
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
# Every value goes to hbac-cli as one word, whatever it holds (parallel's --quote).
seq 1 "$n" | parallel --will-cite --halt now,fail=1 --quote \
  "$cli" "${job[@]}" "$@" --jobs 1 --shard "{}/$n" --out "$out/shard-{}.json"  > /dev/null
"$cli" merge "$out"/shard-*.json
