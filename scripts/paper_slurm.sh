#!/usr/bin/env bash
# rope_paper's experiment in shards: on a Slurm cluster as a job array followed by a merge job
# that waits for it (afterok), or here (--local) as background processes followed by the merge.
# Usage: scripts/paper_slurm.sh [--shards N] [--out DIR] [--local [--jobs J]] [--bin PATH]
#                               [rope_paper flags...]
#   e.g. scripts/paper_slurm.sh --shards 32 --out paper            (the paper's sample counts)
#        scripts/paper_slurm.sh --local --jobs 2 --shards 4 --out p --quick
# Needs build/bin/rope_paper (or --bin; ./scripts/test.sh or cmake --build build) on a file system the
# nodes share. Shards run one job at a time each (their timings are what is charted): give each
# one CPU of its own. Run again with the same arguments after a failed shard: only the shards
# without outputs (DIR/shards/K/shard.json) run again, then the merge. sbatch's own settings
# (partition, time limit, account) come from its environment: SBATCH_PARTITION,
# SBATCH_TIMELIMIT, SBATCH_ACCOUNT (docs/cluster.md).
set -euo pipefail
cd "$(dirname "$0")/.."
usage() { sed -n '2,13p' "$0" | sed 's/^# \{0,1\}//'; }
die() { echo "paper_slurm: $*" >&2; exit 2; }
# jobInfo, ranges, settleEarlierSubmission
source "$(dirname "${BASH_SOURCE[0]}")/lib/slurm.sh"
shards=16
out=paper
local_run=0
jobs=2
bin=build/bin/rope_paper
extra=()
while [ $# -gt 0 ]; do
  case "$1" in
    --shards|--out|--jobs|--bin)
      [ $# -ge 2 ] || die "$1 needs a value (see --help)"
      case "$1" in --shards) shards=$2 ;; --out) out=$2 ;; --jobs) jobs=$2 ;; --bin) bin=$2 ;; esac
      shift 2 ;;
    --local) local_run=1; shift ;;
    --shard|--shard=*|--merge|--merge=*|--out=*|--shards=*)
      die "'$1' is this script's to set: give --shards N and --out DIR (see --help)" ;;
    -h|--help) usage; exit 0 ;;
    *) extra+=("$1"); shift ;;
  esac
done
case "$shards" in ''|*[!0-9]*) die "--shards must be a positive integer (got '$shards')" ;; esac
case "$jobs" in ''|*[!0-9]*) die "--jobs must be a positive integer (got '$jobs')" ;; esac
if [ "$shards" -lt 1 ] || [ "$jobs" -lt 1 ]; then
  die "--shards and --jobs must be at least 1"
fi
[ -n "$out" ] || die "--out must name a folder"
[ -x "$bin" ] || die "$bin is not built (./scripts/test.sh, or cmake --build build)"
bin=$(cd "$(dirname "$bin")" && pwd)/$(basename "$bin")
if [ "$local_run" = 0 ] && ! command -v sbatch > /dev/null; then
  die "sbatch not found: run this on a Slurm login node, or here with --local"
fi
mkdir -p "$out/shards" || die "cannot create $out/shards"
out=$(cd "$out" && pwd)

# The experiment these shards belong to: a folder holds one. Shard outputs from other settings
# would be refused by the merge; say so now, before anything runs.
quoted=""
for a in "${extra[@]}"; do quoted+=" $(printf '%q' "$a")"; done
experiment="shards=$shards flags=$quoted"
if [ -f "$out/shards/experiment" ] && [ "$(cat "$out/shards/experiment")" != "$experiment" ]; then
  die "$out/shards holds the shards of another experiment ($(cat "$out/shards/experiment")); give another --out, or remove it"
fi
printf '%s\n' "$experiment" > "$out/shards/experiment"

# The shards still to run: those without a shard.json (rope_paper writes it last).
todo=()
for k in $(seq 1 "$shards"); do
  [ -s "$out/shards/$k/shard.json" ] || todo+=("$k")
done
dirs=()
for k in $(seq 1 "$shards"); do dirs+=("$out/shards/$k"); done

if [ "$local_run" = 1 ]; then
  # At most $jobs shards at once; any failure fails the run before the merge.
  pids=()
  failed=0
  echo "paper_slurm: ${#todo[@]} of $shards shards to run here, $jobs at a time; outputs in $out"
  for k in "${todo[@]}"; do
    "$bin" --shard "$k/$shards" --out "$out/shards/$k" "${extra[@]}" > "$out/shards/$k.log" 2>&1 &
    pids+=($!)
    if [ "${#pids[@]}" -ge "$jobs" ]; then
      wait "${pids[0]}" || failed=1
      pids=("${pids[@]:1}")
    fi
  done
  for p in "${pids[@]}"; do wait "$p" || failed=1; done
  if [ "$failed" = 1 ]; then
    echo "paper_slurm: a shard failed (see $out/shards/*.log); run the same command again to rerun it" >&2
    exit 1
  fi
  exec "$bin" --merge "${dirs[@]}" --out "$out"
fi

# An earlier submission to this folder: refused while it runs, its stuck merge cancelled.
settleEarlierSubmission "$out/shards/jobs" "$out" paper_slurm shards

merge_dirs=""
for d in "${dirs[@]}"; do merge_dirs+=" $(printf '%q' "$d")"; done
qbin=$(printf '%q' "$bin")
qout=$(printf '%q' "$out")
dependency=()
array=""
if [ "${#todo[@]}" -gt 0 ]; then
  list=$(ranges "${todo[@]}")
  array=$(sbatch --parsable --array="$list" --cpus-per-task=1 --job-name=rope_paper \
    --output="$out/shards/%a.log" \
    --wrap="$qbin --shard \${SLURM_ARRAY_TASK_ID}/$shards --out $qout/shards/\${SLURM_ARRAY_TASK_ID}$quoted")
  array=${array%%;*}
  dependency=(--dependency=afterok:"$array")
fi
merge=$(sbatch --parsable "${dependency[@]}" --job-name=rope_paper_merge --cpus-per-task=1 \
  --output="$out/merge.log" --wrap="$qbin --merge$merge_dirs --out $qout")
merge=${merge%%;*}
printf '%s %s\n' "${array:--}" "$merge" > "$out/shards/jobs"  # "-": no array this time
if [ -n "$array" ]; then
  echo "paper_slurm: job array $array: ${#todo[@]} of $shards shards (tasks $list); merge job $merge after it; outputs in $out"
else
  echo "paper_slurm: all $shards shards have outputs; merge job $merge; outputs in $out"
fi
