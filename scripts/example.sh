#!/usr/bin/env bash
# Installs, builds, and runs Anima on the bundled example (the seed lecture's BML block).
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/setup.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc 2>/dev/null || echo 2)"
./build/anima perform --scene examples/seed_lecture.scene.json examples/seed_lecture.bml
