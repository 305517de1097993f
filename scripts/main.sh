#!/usr/bin/env bash
# The main job: installs what is missing, builds rope (Release), and flies the env2 scenario in
# closed loop: explore, map, plan home with RRT-Rope, fly home, check against the true mesh.
# Writes out/env2/ (report.png, renders, metrics.json, path.csv, trajectory.csv, map.bt, cloud.pcd).
# Usage: scripts/main.sh [extra rope_fly flags, e.g. --seed 3]
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
build=${ROPE_BUILD_DIR:-build}
# Same configuration as scripts/test.sh, so that running both builds once.
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DROPE_WERROR=ON > /dev/null
cmake --build "$build" -j2 --target rope_fly
"$build/bin/rope_fly" --world worlds/env2.yaml --out out/env2 "$@"
echo "main: report written to out/env2/report.png"
