#!/usr/bin/env bash
# Installs the Debian 12 packages rope needs. Idempotent: does nothing when all are present.
set -euo pipefail

packages=(
  cmake g++ make pkg-config
  libeigen3-dev libbullet-dev liboctomap-dev libassimp-dev
  libpcl-dev libompl-dev libosmesa6-dev libpng-dev libcairo2-dev fonts-dejavu-core
  libyaml-cpp-dev libcli11-dev libnanoflann-dev nlohmann-json3-dev libtbb-dev
  libgtest-dev libgmock-dev
  libcgal-dev libgmp-dev libmpfr-dev
  # rope_bench_planner --ompl-log is read by OMPL's ompl_benchmark_statistics.py (ompl-demos, a
  # python3 script) in tests/ompl_log_cli_test.cc; the charts (charts/) draw with PLplot's cairo
  # PNG device (pngcairo, in plplot-driver-cairo).
  ompl-demos python3 libplplot-dev plplot-driver-cairo
  # scripts/fuzz.sh and scripts/sanitize.sh: clang 14 with libFuzzer and its sanitizer runtimes,
  # llvm-symbolizer for readable reports (g++'s ASan/UBSan runtimes come with g++).
  clang-14 libfuzzer-14-dev libclang-rt-14-dev llvm-14
  # rope_fly's viewer.html embeds three.js r111 (libjs-three, MIT); the browser test opens it in
  # headless Chromium and reads scene.glb with assimp info (assimp-utils).
  libjs-three chromium assimp-utils
  # scripts/check_house.sh: the format (clang-format 14) and function sizes (universal-ctags).
  clang-format-14 universal-ctags
)

source "$(dirname "${BASH_SOURCE[0]}")/lib/apt.sh"
installMissingPackages install-deps "${packages[@]}"
