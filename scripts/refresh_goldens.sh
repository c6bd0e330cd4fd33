#!/usr/bin/env bash
# Regenerates the golden timelines that tests/realizer/golden_tests.cpp compares against:
# for every tests/golden/realize/NAME.bml, the timeline JSON of
#   anima realize --no-idle --fps 10 --timeline NAME.timeline.json NAME.bml
# run in tests/golden/realize (the GLB goes to a temporary folder and is thrown away).
# 10 fps keeps the files small; --no-idle keeps breathing and saccades out of them, so a golden
# changes only when what a behaviour does changes.
#
# Usage: scripts/refresh_goldens.sh [ANIMA]     (ANIMA defaults to build/anima; build it first:
#        cmake --build build --target anima)
# Then look at `git diff --stat tests/golden` and say in the commit why the motion changed.
# Each document is realized twice and the two timelines must be byte-identical; the script
# stops if they are not (a golden must be deterministic).
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
anima=${1:-build/anima}
case "$anima" in /*) ;; *) anima="$root/$anima" ;; esac
if [ ! -x "$anima" ]; then
  echo "refresh_goldens.sh: $anima is not built (cmake --build build --target anima)" >&2
  exit 2
fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd tests/golden/realize
shopt -s nullglob
n=0
for doc in *.bml; do
  name=${doc%.bml}
  for run in 1 2; do
    status=0
    "$anima" realize --no-idle --fps 10 -o "$tmp/$name.glb" --timeline "$tmp/$name.$run.json" "$doc" >/dev/null || status=$?
    if [ "$status" -ne 0 ]; then
      echo "refresh_goldens.sh: anima realize $doc exited $status" >&2
      exit 1
    fi
  done
  if ! cmp -s "$tmp/$name.1.json" "$tmp/$name.2.json"; then
    echo "refresh_goldens.sh: two runs of $doc differ; a golden must be deterministic" >&2
    exit 1
  fi
  if cmp -s "$tmp/$name.1.json" "$name.timeline.json"; then
    echo "unchanged  $name.timeline.json"
  else
    cp "$tmp/$name.1.json" "$name.timeline.json"
    echo "written    $name.timeline.json"
  fi
  n=$((n + 1))
done
# A golden whose document is gone would never be compared again.
for golden in *.timeline.json; do
  if [ ! -f "${golden%.timeline.json}.bml" ]; then
    rm "$golden"
    echo "removed    $golden (no ${golden%.timeline.json}.bml)"
  fi
done
echo "$n goldens in tests/golden/realize"
