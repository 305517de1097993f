#!/usr/bin/env bash
# rope_paper's experiment in shards: on a Slurm cluster as a job array followed by a merge job
# that waits for it, or here (--local) as background processes followed by the merge.
# Usage: scripts/paper_slurm.sh [--shards N] [--out DIR] [--local [--jobs J]] [rope_paper flags...]
#   e.g. scripts/paper_slurm.sh --shards 32 --out paper            (the paper's sample counts)
#        scripts/paper_slurm.sh --local --jobs 2 --shards 4 --out p --quick
# Needs build/bin/rope_paper (./scripts/test.sh or cmake --build build) on a file system the
# nodes share. Shards run one job at a time each (their timings are what is charted): give each
# one CPU of its own.
set -euo pipefail
cd "$(dirname "$0")/.."
shards=16
out=paper
local_run=0
jobs=2
extra=()
while [ $# -gt 0 ]; do
  case "$1" in
    --shards) shards=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --local) local_run=1; shift ;;
    --jobs) jobs=$2; shift 2 ;;
    -h|--help) sed -n '2,10p' "$0"; exit 0 ;;
    *) extra+=("$1"); shift ;;
  esac
done
case "$shards" in ''|*[!0-9]*) echo "paper_slurm: --shards must be a positive integer (got '$shards')" >&2; exit 2 ;; esac
case "$jobs" in ''|*[!0-9]*) echo "paper_slurm: --jobs must be a positive integer (got '$jobs')" >&2; exit 2 ;; esac
if [ "$shards" -lt 1 ] || [ "$jobs" -lt 1 ]; then
  echo "paper_slurm: --shards and --jobs must be at least 1" >&2
  exit 2
fi
bin=$PWD/build/bin/rope_paper
if [ ! -x "$bin" ]; then
  echo "paper_slurm: $bin is not built (./scripts/test.sh, or cmake --build build)" >&2
  exit 2
fi
mkdir -p "$out/shards"
out=$(cd "$out" && pwd)

if [ "$local_run" = 1 ]; then
  # At most $jobs shards at once; any failure fails the run before the merge.
  pids=()
  failed=0
  for k in $(seq 1 "$shards"); do
    "$bin" --shard "$k/$shards" --out "$out/shards/$k" "${extra[@]}" > "$out/shards/$k.log" 2>&1 &
    pids+=($!)
    if [ "${#pids[@]}" -ge "$jobs" ]; then
      wait "${pids[0]}" || failed=1
      pids=("${pids[@]:1}")
    fi
  done
  for p in "${pids[@]}"; do wait "$p" || failed=1; done
  if [ "$failed" = 1 ]; then
    echo "paper_slurm: a shard failed (see $out/shards/*.log)" >&2
    exit 1
  fi
  dirs=()
  for k in $(seq 1 "$shards"); do dirs+=("$out/shards/$k"); done
  exec "$bin" --merge "${dirs[@]}" --out "$out"
fi

if ! command -v sbatch > /dev/null; then
  echo "paper_slurm: sbatch not found: run this on a Slurm login node, or here with --local" >&2
  exit 2
fi
quoted=""
for a in "${extra[@]}"; do quoted+=" $(printf '%q' "$a")"; done
array=$(sbatch --parsable --array=1-"$shards" --cpus-per-task=1 --job-name=rope_paper \
  --output="$out/shards/%a.log" \
  --wrap="$bin --shard \${SLURM_ARRAY_TASK_ID}/$shards --out $out/shards/\${SLURM_ARRAY_TASK_ID}$quoted")
merge_dirs=""
for k in $(seq 1 "$shards"); do merge_dirs+=" $out/shards/$k"; done
merge=$(sbatch --parsable --dependency=afterok:"$array" --job-name=rope_paper_merge \
  --output="$out/merge.log" --wrap="$bin --merge$merge_dirs --out $out")
echo "paper_slurm: shards in job array $array, merge in job $merge; outputs in $out"
