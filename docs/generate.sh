#!/usr/bin/env bash
# Regenerates the generated tables of the docs. A generated block is
#
#   <!-- generated: ARGS -->
#   ...what `build/app/hbac-cli ARGS` prints...
#   <!-- end generated -->
#
# so every such figure sits beside the command that prints it and is never typed. A block
#
#   <!-- measured: ARGS -->
#
# is the same for a timing (`bench`): it is written like the others, but as a timing differs from
# run to run and from machine to machine, --check leaves it alone. ARGS that begin with `hbac `
# run the workbench (HBAC_GUI, default build/app/hbac) on the offscreen platform.
#
#   bash docs/generate.sh [--check] [FILE...]     (default: docs/results.md README.md)
#
# --check writes nothing: it prints the difference and exits 1 when a block is not what its
# command prints now. ONLY=REGEX limits the run to the blocks whose ARGS match (the others are
# kept as they are); HBAC_CLI names the program (default build/app/hbac-cli).
set -euo pipefail
cd "$(dirname "$0")/.."
check=0
if [[ "${1:-}" == --check ]]; then
  check=1
  shift
fi
files=("$@")
((${#files[@]})) || files=(docs/results.md README.md)
cli=${HBAC_CLI:-build/app/hbac-cli}
gui=${HBAC_GUI:-build/app/hbac}
begin='^<!-- (generated|measured): (.*) -->$'
status=0
blocks=0
timings=0
for f in "${files[@]}"; do
  [[ -f $f ]] || { echo "generate.sh: no file $f" >&2; exit 2; }
  new=$(mktemp)
  trap 'rm -f "$new"' EXIT
  mode=copy # copy: outside a block; skip: an old block being replaced; keep: a block left as it is
  while IFS= read -r line || [[ -n $line ]]; do
    if [[ $mode != copy ]]; then
      if [[ $line == '<!-- end generated -->' ]]; then
        mode=copy
        printf '%s\n' "$line" >>"$new"
      elif [[ $mode == keep ]]; then
        printf '%s\n' "$line" >>"$new"
      fi
      continue
    fi
    printf '%s\n' "$line" >>"$new"
    if [[ $line =~ $begin ]]; then
      kind=${BASH_REMATCH[1]}
      args=${BASH_REMATCH[2]}
      if [[ -n ${ONLY:-} && ! $args =~ $ONLY ]] || [[ $kind == measured && $check == 1 ]]; then
        [[ $kind == measured ]] && timings=$((timings + 1))
        mode=keep
        continue
      fi
      read -ra argv <<<"$args"
      program=("$cli")
      if [[ ${argv[0]} == hbac ]]; then
        program=(env QT_QPA_PLATFORM=offscreen "$gui")
        argv=("${argv[@]:1}")
      fi
      echo "generate.sh: $args" >&2
      if ! "${program[@]}" "${argv[@]}" >>"$new" 2>/dev/null; then
        echo "generate.sh: $f: '$args' failed" >&2
        exit 2
      fi
      blocks=$((blocks + 1))
      mode=skip
    fi
  done <"$f"
  if [[ $mode != copy ]]; then
    echo "generate.sh: $f: a block has no '<!-- end generated -->'" >&2
    exit 2
  fi
  if ((check)); then
    if ! diff -u "$f" "$new" >&2; then
      echo "generate.sh: $f: the generated blocks above differ from what their commands print" >&2
      status=1
    fi
  else
    cmp -s "$f" "$new" || cp "$new" "$f"
  fi
  rm -f "$new"
done
echo "generate.sh: $blocks blocks $( ((check)) && echo checked || echo written)$( ((timings)) && echo ", $timings timings left as they are")" >&2
exit $status
