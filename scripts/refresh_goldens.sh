#!/usr/bin/env bash
# Regenerates the golden outputs the tests compare against:
# - tests/realizer/golden_tests.cpp: for every tests/golden/realize/NAME.bml, the timeline JSON of
#     anima realize --no-idle --fps 10 --timeline NAME.timeline.json NAME.bml
#   run in tests/golden/realize (the GLB goes to a temporary folder and is thrown away).
#   10 fps keeps the files small; --no-idle keeps breathing and saccades out of them, so a golden
#   changes only when what a behaviour does changes.
# - tests/cli/schedule_golden_tests.cpp: for every document listed in
#   tests/golden/schedule/DOCUMENTS (paths under tests/data), the text speech model's plan and
#   feedback, run in tests/data:
#     anima schedule --tts text DOC   -> tests/golden/schedule/NAME.schedule.json
#     anima perform --tts text DOC    -> tests/golden/schedule/NAME.feedback.txt
#   NAME is DOC with every '/' made '__'. Standard output only, then a last line "exit N".
#   These must not move when speech synthesis changes: `--tts text` keeps the old plans.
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
# install RUN1 RUN2 GOLDEN LABEL: stops when the two runs differ, else makes GOLDEN the first
# run and says whether it changed.
install() {
  if ! cmp -s "$1" "$2"; then
    echo "refresh_goldens.sh: two runs of $4 differ; a golden must be deterministic" >&2
    exit 1
  fi
  if cmp -s "$1" "$3"; then
    echo "unchanged  $3"
  else
    cp "$1" "$3"
    echo "written    $3"
  fi
}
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
  install "$tmp/$name.1.json" "$tmp/$name.2.json" "$name.timeline.json" "$doc"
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

# The text model's plans and feedback.
cd "$root/tests/data"
golden_dir="$root/tests/golden/schedule"
m=0
declare -A listed=()
while IFS= read -r doc || [ -n "$doc" ]; do
  case "$doc" in ''|'#'*) continue ;; esac
  if [ ! -f "$doc" ]; then
    echo "refresh_goldens.sh: $doc (tests/golden/schedule/DOCUMENTS) is not in tests/data" >&2
    exit 1
  fi
  name=${doc//\//__}
  for kind in schedule feedback; do
    case $kind in schedule) command=schedule; file="$name.schedule.json" ;; feedback) command=perform; file="$name.feedback.txt" ;; esac
    listed[$file]=1
    for run in 1 2; do
      status=0
      "$anima" "$command" --tts text "$doc" >"$tmp/out.$run" 2>/dev/null || status=$?
      echo "exit $status" >>"$tmp/out.$run"
    done
    install "$tmp/out.1" "$tmp/out.2" "$golden_dir/$file" "anima $command $doc"
  done
  m=$((m + 1))
done <"$golden_dir/DOCUMENTS"
for golden in "$golden_dir"/*.schedule.json "$golden_dir"/*.feedback.txt; do
  file=$(basename "$golden")
  if [ -z "${listed[$file]:-}" ]; then
    rm "$golden"
    echo "removed    schedule/$file (not in DOCUMENTS)"
  fi
done
echo "$m documents' plans in tests/golden/schedule"
