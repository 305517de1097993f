#!/usr/bin/env bash
# A seeded soak of the closed-loop flight: rope_bench_fly --seeds over many worlds, in small
# batches (one world, a few seeds, one process, one CSV each, so that a stopped soak loses at most
# the batches in flight), spread over parallel workers until a wall-clock budget, then merged
# (rope_bench_fly --merge): successes, contacts, minimum clearance and the worst seeds per world.
#
# Usage: scripts/soak.sh [--budget SECONDS] [--workers N] [--batch SEEDS] [--seeds PER_WORLD]
#                        [--worlds a,b,c] [--out DIR] [--bin PATH]
#   --budget   no batch starts after this many seconds (default 3600; 0 = none)
#   --workers  parallel rope_bench_fly processes, each with one lidar/mapping thread (default 2)
#   --batch    seeds per batch (default 5)
#   --seeds    seeds per world at most (default 200; with the 7 default worlds, 1,400 flights)
#   --worlds   default env1,env2,env3,stope-depth-30,stope-depth-60,stope-depth-120,stope-depth-200
#   --out      directory of the batch CSVs, their logs and merged.txt (default build/soak)
#   --bin      rope_bench_fly to run (default build/bin/rope_bench_fly, built if missing)
# Batches go seed block by seed block, every world in each block, so that a budget cut leaves
# every world about the same seeds. A cluster runs the same batches as separate jobs:
#   rope_bench_fly --seeds 5 --first-seed F --worlds W --threads 1 --csv W_F.csv
# and merges their CSVs with rope_bench_fly --merge.
# Exit: 0 when no flight touched the mesh or left the mine's free region, 1 otherwise.
set -euo pipefail
cd "$(dirname "$0")/.."
budget=3600
workers=2
batch=5
per_world=200
worlds=env1,env2,env3,stope-depth-30,stope-depth-60,stope-depth-120,stope-depth-200
out=build/soak
bin=build/bin/rope_bench_fly
while [ $# -gt 0 ]; do
  case "$1" in
    --budget) budget=$2; shift 2 ;;
    --workers) workers=$2; shift 2 ;;
    --batch) batch=$2; shift 2 ;;
    --seeds) per_world=$2; shift 2 ;;
    --worlds) worlds=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --bin) bin=$2; shift 2 ;;
    -h|--help) sed -n '2,21p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "soak.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
for v in "$budget" "$workers" "$batch" "$per_world"; do
  if ! [[ "$v" =~ ^[0-9]+$ ]]; then echo "soak.sh: '$v' is not a non-negative integer" >&2; exit 2; fi
done
if [ "$workers" -lt 1 ] || [ "$batch" -lt 1 ] || [ "$per_world" -lt 1 ]; then
  echo "soak.sh: --workers, --batch and --seeds must be at least 1" >&2
  exit 2
fi
if [ ! -x "$bin" ]; then
  scripts/install-deps.sh
  cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DROPE_WERROR=ON > /dev/null
  cmake --build build -j2 --target rope_bench_fly
fi
mkdir -p "$out"
IFS=, read -r -a world_list <<< "$worlds"

# The batch list, seed block by seed block.
jobs=()
for ((first = 1; first <= per_world; first += batch)); do
  n=$(( per_world - first + 1 < batch ? per_world - first + 1 : batch ))
  for w in "${world_list[@]}"; do jobs+=("$w $first $n"); done
done

start=$(date +%s)
worker() {
  local k=$1 i w first n elapsed
  for ((i = k; i < ${#jobs[@]}; i += workers)); do
    read -r w first n <<< "${jobs[$i]}"
    elapsed=$(( $(date +%s) - start ))
    if [ "$budget" -gt 0 ] && [ "$elapsed" -ge "$budget" ]; then break; fi
    local csv="$out/${w}_seed${first}.csv"
    if [ -s "$csv" ]; then continue; fi  # done by an earlier run of the same soak
    if ! "$bin" --seeds "$n" --first-seed "$first" --worlds "$w" --threads 1 --csv "$csv" \
        > "$out/${w}_seed${first}.log" 2>&1; then
      # Exit 1 is a flight that failed (the CSV says which); anything else is a batch that did not run.
      if [ ! -s "$csv" ]; then echo "soak: batch $w seeds $first+$n did not run (log: $out/${w}_seed${first}.log)" >&2; fi
    fi
    echo "soak: worker $k: $w seeds $first..$(( first + n - 1 )) done after $(( $(date +%s) - start )) s"
  done
}
pids=()
for ((k = 0; k < workers; ++k)); do worker "$k" & pids+=($!); done
for p in "${pids[@]}"; do wait "$p"; done

csvs=("$out"/*.csv)
if [ ! -e "${csvs[0]}" ]; then echo "soak: no batch finished" >&2; exit 1; fi
"$bin" --merge "${csvs[@]}" | tee "$out/merged.txt"
echo "soak: ${#csvs[@]} batches in $(( $(date +%s) - start )) s; tables in $out/merged.txt"
# The verdict: the merged totals line, "all worlds: N flights, L landed, C contacts, E
# left_region episodes, ...": 0 contacts and 0 left_region episodes pass (a flight that stopped
# safely, hovering, is reported among the failures but is not a contact).
totals=$(grep '^all worlds:' "$out/merged.txt" || true)
if [[ "$totals" =~ ,\ 0\ contacts,\ 0\ left_region ]]; then exit 0; fi
exit 1
