#!/usr/bin/env bash
# Takes the screenshots of docs/user-guide.md with the workbench's scripted-run options, in a
# settings profile of its own (the window's layout is the default one, whatever yours is).
# Usage: bash docs/screenshots.sh [BUILD_DIR]   (no display needed: it uses the offscreen platform,
# on a screen of 1280 x 720, and 1024 x 768 for presenter mode, as a classroom projector).
set -euo pipefail
cd "$(dirname "$0")/.."
hbac="${1:-build}/app/hbac"
out=docs/guide
mkdir -p "$out"
profile=$(mktemp -d)
trap 'rm -rf "$profile"' EXIT
screens=$PWD/tests/app/screens
shot() { # NAME ARGS...   (SCREEN=WxH before it for another screen)
  local name=$1; shift
  HOME="$profile" XDG_CONFIG_HOME="$profile/config" \
    QT_QPA_PLATFORM="offscreen:configfile=$screens/${SCREEN:-1280x720}.json" \
    "$hbac" "$@" --screenshot "$out/$name.png" 2>&1 | grep -v -e XDG_RUNTIME_DIR -e propagateSizeHints || true
  rm -rf "$profile/config"
}
shot window        --preset table2-indirect-erl-budget --seed 3 --autostart --speed max --after 0.5 --panel plots
shot lesson        --preset lessons/3-two-level-phases --autostart --speed max --after 0.35 --panel plots
shot phases        --preset ri-indirect --autostart --speed max --after 1 --panel phases
shot parameters    --preset ri-indirect --after 0.5 --panel parameters
shot inspector     --preset table1-case2-indirect-25hz --autostart --speed max --after 2 --panel inspector
shot table         --preset table1-case1-indirect-50hz --reproduce --after 0.5 --panel table
shot curves        --preset table1-case2-indirect-25hz --sweep 1-30 --grid "bac.noise=0.1,0.2,0.4" --after 0.5 --panel curves
shot heatmap       --preset ri-indirect --sweep 1-15 --grid "ri.k1=0.2,0.35,0.5 ri.k2=0.07,0.14,0.28" --after 0.5 --panel heatmap
SCREEN=1024x768 shot presenter --preset lessons/4-response-induction --autostart --speed max --after 3 --presenter --panel plots
shot dark          --preset lessons/4-response-induction --autostart --speed max --after 2 --theme dark --panel plots
ls -l "$out"
