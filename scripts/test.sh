#!/usr/bin/env bash
# Installs, builds and runs every test: a warnings-as-errors build with g++, then the same suite
# under AddressSanitizer + UndefinedBehaviorSanitizer with clang, including a bounded fuzz run of
# each reader. The last thing printed is CTest's summary of the sanitizer run.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/setup.sh
jobs=$(nproc 2>/dev/null || echo 2)

cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DANIMA_WERROR=ON
cmake --build build -j"$jobs"
ctest --test-dir build -j"$jobs" --output-on-failure

cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DANIMA_WERROR=ON \
  -DCMAKE_CXX_COMPILER=clang++ -DANIMA_SANITIZE=ON -DANIMA_FUZZ=ON -DANIMA_BENCH=OFF
cmake --build build-asan -j"$jobs"
ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
  ctest --test-dir build-asan -j"$jobs" --output-on-failure
