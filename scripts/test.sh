#!/usr/bin/env bash
# Installs what is missing, builds rope (Release, warnings as errors) and runs every ctest test.
# Usage: scripts/test.sh            (build directory: build/, or $ROPE_BUILD_DIR)
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
build=${ROPE_BUILD_DIR:-build}
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DROPE_WERROR=ON
cmake --build "$build" -j2
ctest --test-dir "$build" --output-on-failure -j2
