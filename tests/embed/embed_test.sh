#!/usr/bin/env bash
# Installs the build into a scratch prefix, builds examples/embed against that installed tree
# with find_package(anima), and runs it: what another project does with Anima.
#   embed_test.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$1
source=$2
prefix="$build/embed-test/install"
rm -rf "$build/embed-test"
cmake --install "$build" --prefix "$prefix" >/dev/null
cmake -S "$source/examples/embed" -B "$build/embed-test/build" -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build/embed-test/build" >/dev/null
# Nothing of the build tree is used: the installed header and library only.
test -f "$prefix/include/anima/anima.h"
test -f "$prefix/lib/cmake/anima/animaConfig.cmake"
! grep -q "$source/include" "$build/embed-test/build/CMakeCache.txt"
"$build/embed-test/build/embed"
