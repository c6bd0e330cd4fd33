#!/usr/bin/env bash
# Installs, builds, and realizes the bundled example (the seed lecture's BML block): an animated
# GLB of the default character (build/seed_lecture.glb, open it in Blender or any glTF viewer) and
# its timeline, then prints the BML feedback of the same run.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/setup.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc 2>/dev/null || echo 2)"
./build/anima realize --scene examples/seed_lecture.scene.json examples/seed_lecture.bml \
  -o build/seed_lecture.glb --timeline build/seed_lecture.timeline.json --feedback build/seed_lecture.feedback.txt
cat build/seed_lecture.feedback.txt
