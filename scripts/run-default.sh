#!/bin/sh
# The README's main command: install dependencies, build, and run the main
# job on the built-in default turbine.
set -eu
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
jobs=$(nproc 2>/dev/null || echo 2)
cmake -S . -B build -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build build -j "$jobs" >/dev/null
if ./build/cli/yawsweep --help 2>/dev/null | grep -q '^  run '; then
  exec ./build/cli/yawsweep run "$@"
fi
exec ./build/cli/yawsweep curve "$@"
