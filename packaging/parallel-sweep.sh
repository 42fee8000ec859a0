#!/usr/bin/env bash
# Runs one hbac-cli sweep in N shards with GNU parallel (locally, or on several machines with
# parallel's --sshlogin and a shared folder), then merges them into exactly the result an
# unsharded sweep prints. Extra sweep options follow the seeds (values without spaces):
#   packaging/parallel-sweep.sh 4 presets/table1-case1-indirect-50hz.json 1-300 > sweep.json
#   packaging/parallel-sweep.sh 8 presets/ri-indirect.json 1-40 --grid ri.k1=0.2,0.35 > grid.json
set -euo pipefail
n=$1 preset=$2 seeds=$3
shift 3
extra="$*"
out=$(mktemp -d)
seq 1 "$n" | parallel --halt now,fail=1 \
  "build/app/hbac-cli sweep --preset $preset --seeds $seeds $extra --jobs 1 --shard {}/$n --out $out/shard-{}.json > /dev/null"
build/app/hbac-cli merge "$out"/shard-*.json
rm -r "$out"
