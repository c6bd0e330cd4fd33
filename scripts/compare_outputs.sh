#!/usr/bin/env bash
# Compares two builds of anima output for output: `check`, `schedule` and `perform` on every
# file given (default: the markup files of tests/data and examples), stdout, stderr and exit
# code together. Prints each file and command that differ, then a count; exits 1 on any
# difference. For the random blocks and hostile inputs of docs/BENCHMARKS.md:
#   python3 scripts/random_blocks.py /tmp/rnd 1300 && scripts/compare_outputs.sh OLD NEW /tmp/rnd/*.bml
#   python3 scripts/hostile_inputs.py /tmp/hostile && scripts/compare_outputs.sh OLD NEW /tmp/hostile/*.bml
#
#   scripts/compare_outputs.sh OLD_ANIMA NEW_ANIMA [FILE...]
set -uo pipefail
if [ $# -lt 2 ]; then
  echo "usage: scripts/compare_outputs.sh OLD_ANIMA NEW_ANIMA [FILE...]" >&2
  exit 2
fi
old=$1 new=$2
shift 2
root=$(cd "$(dirname "$0")/.." && pwd)
files=("$@")
if [ ${#files[@]} -eq 0 ]; then
  mapfile -t files < <(find "$root/tests/data" "$root/examples" -type f \( -name '*.bml' -o -name '*.xml' \
    -o -name '*.fml' -o -name '*.vhml' -o -name '*.mpml' \) | sort)
fi
run() { timeout 120 "$1" "$2" "$3" 2>&1; echo "rc=$?"; }
compared=0 differing=0
for f in "${files[@]}"; do
  for cmd in check schedule perform; do
    compared=$((compared + 1))
    if [ "$(run "$old" "$cmd" "$f")" != "$(run "$new" "$cmd" "$f")" ]; then
      differing=$((differing + 1))
      echo "differs: $cmd $f"
    fi
  done
done
echo "compared $compared, differing $differing"
[ "$differing" -eq 0 ]
