#!/bin/sh
# Instructions per typical block (docs/BENCHMARKS.md): callgrind counts of anima-bench-loop at
# two loop lengths, the difference divided by the extra iterations, so start-up cancels out.
#   scripts/instruction_counts.sh [build dir]   (needs valgrind; the build must have ANIMA_BENCH)
set -eu
build=${1:-build}
loop="$build/anima-bench-loop"
count() {
  valgrind --tool=callgrind --callgrind-out-file=/dev/null "$loop" "$1" "$2" 2>&1 >/dev/null |
    sed -n 's/.*Collected : \([0-9]*\).*/\1/p'
}
for mode in pugixml domwalk read schedule; do
  a=$(count "$mode" 100)
  b=$(count "$mode" 600)
  echo "$mode: $(( (b - a) / 500 )) instructions per block"
done
