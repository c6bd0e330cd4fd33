#!/usr/bin/env bash
# Installs everything Anima needs to build and test on Debian 12 (bookworm).
# Works as root or through sudo. Idempotent.
set -euo pipefail
cd "$(dirname "$0")/.."

if [ "$(id -u)" -eq 0 ]; then SUDO=""; else SUDO="sudo"; fi

packages=(
  build-essential cmake ninja-build pkg-config git
  clang lld libclang-rt-dev
  libpugixml-dev libglm-dev libtinygltf-dev libopenal-dev flite1-dev doctest-dev
  libbenchmark-dev libcli11-dev nlohmann-json3-dev libboost-dev
  libxml2-utils
  chromium
)
# Node.js and npm only when absent: a machine may already have them from elsewhere (NodeSource
# ships npm inside its nodejs package, which conflicts with Debian's npm package).
if ! command -v node >/dev/null 2>&1 || ! command -v npm >/dev/null 2>&1; then
  packages+=(nodejs npm)
fi
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -q
  $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

# Test tools from npm (the glTF validator, three.js as an independent oracle, playwright-core to
# drive Debian's chromium, ws); the viewer's packages (three.js, three-vrm, esbuild), bundled into
# `anima serve` at build time. Reinstalled when package.json is newer than what is installed.
for dir in tests/js viewer; do
  if [ -f "$dir/package.json" ] && { [ ! -d "$dir/node_modules" ] || [ "$dir/package.json" -nt "$dir/node_modules/.package-lock.json" ]; }; then
    (cd "$dir" && { npm ci --no-audit --no-fund --loglevel=error 2>/dev/null || npm install --no-audit --no-fund --loglevel=error; })
  fi
done
