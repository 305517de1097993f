#!/usr/bin/env bash
# A seeded soak of the closed-loop flight: rope_bench_fly --seeds over many worlds, in small
# batches (one world, a few seeds, one process, one CSV each, so that a stopped soak loses at most
# the batches in flight), spread over parallel workers until a wall-clock budget, then merged
# (rope_bench_fly --merge): successes, contacts, minimum clearance and the worst seeds per world.
#
# Usage: scripts/soak.sh [--budget SECONDS] [--workers N] [--batch SEEDS] [--seeds PER_WORLD]
#                        [--worlds a,b,c] [--out DIR] [--bin PATH] [--slurm]
#   --budget   no batch starts after this many seconds (default 3600; 0 = none)
#   --workers  parallel rope_bench_fly processes, each with one lidar/mapping thread (default 2)
#   --batch    seeds per batch (default 5)
#   --seeds    seeds per world at most (default 200; with the 6 default worlds, 1,200 flights)
#   --worlds   default env1,env2,env3,stope-depth-60,stope-depth-120,stope-depth-200 (not
#              stope-depth-30: it is env2's world, mesh and scenario, so its flights are env2's);
#              name:N flies N seeds of that world instead of --seeds (env1:250,stope-depth-200:20)
#   --out      directory of the batch CSVs, their logs and merged.txt (default build/soak)
#   --bin      rope_bench_fly to run (default build/bin/rope_bench_fly, built if missing)
#   --slurm    submit the batches to Slurm as a job array (one CPU each; --workers N, when given,
#              runs at most N at once) and the merge as a job that waits for it (afterok); no
#              budget (the cluster's time limit: SBATCH_TIMELIMIT). Needs --bin built, on a file
#              system the nodes share. Prints the job ids, the array size and DIR.
#   --merge-only  merge every batch of these settings (refused while one is missing) and judge
# Batches go seed block by seed block, every world in each block, so that a budget cut leaves
# every world about the same seeds. Batch I (a line of DIR/batches.txt) is
#   rope_bench_fly --seeds 5 --first-seed F --worlds W --threads 1 --csv DIR/W_seedF.csv
# and a batch whose CSV is there is not run again: the same command after a stop, a cut budget or
# a failed cluster task runs only the batches still missing.
# Exit: 0 when no flight touched the mesh or left the mine's free region, 1 otherwise (--slurm:
# 0 once submitted; the merge job's exit is the verdict); 2 for bad arguments.
set -euo pipefail
cd "$(dirname "$0")/.."
script=$PWD/scripts/soak.sh
die() { echo "soak.sh: $*" >&2; exit 2; }
# jobInfo, ranges, settleEarlierSubmission
source "$(dirname "${BASH_SOURCE[0]}")/lib/slurm.sh"
budget=3600
budget_given=0
workers=2
workers_given=0
batch=5
per_world=200
worlds=env1,env2,env3,stope-depth-60,stope-depth-120,stope-depth-200
out=build/soak
bin=build/bin/rope_bench_fly
mode=local
task=""
while [ $# -gt 0 ]; do
  case "$1" in
    --budget|--workers|--batch|--seeds|--worlds|--out|--bin|--task)
      [ $# -ge 2 ] || die "$1 needs a value (see --help)"
      case "$1" in
        --budget) budget=$2; budget_given=1 ;;
        --workers) workers=$2; workers_given=1 ;;
        --batch) batch=$2 ;;
        --seeds) per_world=$2 ;;
        --worlds) worlds=$2 ;;
        --out) out=$2 ;;
        --bin) bin=$2 ;;
        --task) task=$2; mode=task ;;  # the cluster's array task: run batch $2 and stop
      esac
      shift 2 ;;
    --slurm) mode=slurm; shift ;;
    --merge-only) mode=merge; shift ;;
    -h|--help) sed -n '2,28p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) die "unknown argument '$1' (see --help)" ;;
  esac
done
for v in "$budget" "$workers" "$batch" "$per_world"; do
  [[ "$v" =~ ^[0-9]+$ ]] || die "'$v' is not a non-negative integer"
done
if [ "$workers" -lt 1 ] || [ "$batch" -lt 1 ] || [ "$per_world" -lt 1 ]; then
  die "--workers, --batch and --seeds must be at least 1"
fi
[ -n "$out" ] || die "--out must name a folder"
IFS=, read -r -a world_list <<< "$worlds"
[ "${#world_list[@]}" -gt 0 ] || die "--worlds is empty"
# "name" flies --seeds seeds, "name:N" N seeds (at most 100000).
declare -A seeds_of=()
names=()
for w in "${world_list[@]}"; do
  [[ "$w" =~ ^([A-Za-z0-9._-]+)(:([0-9]{1,6}))?$ ]] ||
    die "--worlds: '$w' is not a world name (worlds/<name>.yaml), or name:SEEDS"
  name=${BASH_REMATCH[1]}
  n=${BASH_REMATCH[3]:-$per_world}
  [ -f "worlds/$name.yaml" ] || die "--worlds: no scenario worlds/$name.yaml"
  [ -z "${seeds_of[$name]:-}" ] || die "--worlds: $name is named twice"
  [ "$((10#$n))" -ge 1 ] && [ "$((10#$n))" -le 100000 ] || die "--worlds: $w: seeds must be in 1..100000"
  seeds_of[$name]=$((10#$n))
  names+=("$name")
done
if [ "$mode" = slurm ] && [ "$budget_given" = 1 ]; then
  die "--budget is for a soak here: a cluster's jobs stop at its time limit (SBATCH_TIMELIMIT)"
fi
if [ ! -x "$bin" ]; then
  if [ "$mode" != local ]; then die "$bin is not built (./scripts/test.sh, or cmake --build build)"; fi
  scripts/install-deps.sh
  cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DROPE_WERROR=ON > /dev/null
  cmake --build build -j2 --target rope_bench_fly
fi
bin=$(cd "$(dirname "$bin")" && pwd)/$(basename "$bin")
mkdir -p "$out" || die "cannot create $out"
out=$(cd "$out" && pwd)

# The batch list, seed block by seed block: "world first_seed seeds", batch I on line I.
jobs=()
most=0
for w in "${names[@]}"; do [ "${seeds_of[$w]}" -le "$most" ] || most=${seeds_of[$w]}; done
for ((first = 1; first <= most; first += batch)); do
  for w in "${names[@]}"; do
    [ "$first" -le "${seeds_of[$w]}" ] || continue
    n=$(( seeds_of[$w] - first + 1 < batch ? seeds_of[$w] - first + 1 : batch ))
    jobs+=("$w $first $n")
  done
done
csvOf() { local w first n; read -r w first n <<< "$1"; echo "$out/${w}_seed${first}.csv"; }
logOf() { local w first n; read -r w first n <<< "$1"; echo "$out/${w}_seed${first}.log"; }

# Runs batch $1 (a line of the list); 0 when its CSV was written (a failed flight is in it).
runBatch() {
  local w first n csv log
  read -r w first n <<< "$1"
  csv=$(csvOf "$1")
  log=$(logOf "$1")
  if "$bin" --seeds "$n" --first-seed "$first" --worlds "$w" --threads 1 --csv "$csv" > "$log" 2>&1; then
    return 0
  fi
  # Exit 1 is a flight that failed (the CSV says which); anything else is a batch that did not run.
  if [ -s "$csv" ]; then return 0; fi
  echo "soak: batch $w seeds $first+$n did not run (log: $log)" >&2
  return 1
}

# Merges the CSVs given, writes merged.txt and returns the verdict: the merged totals line,
# "all worlds: N flights, L landed, C contacts, E left_region episodes, ...": 0 contacts and 0
# left_region episodes pass (a flight that stopped safely, hovering, is reported among the
# failures but is not a contact).
mergeAndJudge() {
  "$bin" --merge "$@" > "$out/merged.txt"
  cat "$out/merged.txt"
  local totals
  totals=$(grep '^all worlds:' "$out/merged.txt" || true)
  [[ "$totals" =~ ,\ 0\ contacts,\ 0\ left_region ]]
}

case "$mode" in
  task)
    # A Slurm job is a session of its own, and with the kernel's autogroup each session gets a
    # fair share of the CPUs whatever its processes' nice: the task's nice (a niced slurmd,
    # scripts/local_cluster.sh --nice) is given to its session too.
    n=$(nice)
    if [ "$n" -gt 0 ] && [ -w /proc/self/autogroup ]; then echo "$n" > /proc/self/autogroup 2> /dev/null || true; fi
    [[ "$task" =~ ^[0-9]+$ ]] && [ "$task" -ge 1 ] && [ "$task" -le "${#jobs[@]}" ] ||
      die "--task must be a batch number from 1 to ${#jobs[@]} (got '$task')"
    runBatch "${jobs[$((task - 1))]}"
    exit $? ;;
  merge)
    csvs=()
    missing=()
    for j in "${jobs[@]}"; do
      c=$(csvOf "$j")
      if [ -s "$c" ]; then csvs+=("$c"); else missing+=("$(basename "$c")"); fi
    done
    if [ "${#missing[@]}" -gt 0 ]; then
      more=""
      [ "${#missing[@]}" -le 5 ] || more=" ..."
      echo "soak: ${#missing[@]} of ${#jobs[@]} batches have no CSV (${missing[*]:0:5}$more): run the same soak again" >&2
      exit 1
    fi
    if mergeAndJudge "${csvs[@]}"; then exit 0; fi
    exit 1 ;;
  slurm)
    command -v sbatch > /dev/null || die "sbatch not found: run --slurm on a Slurm login node"
    settings="worlds=$worlds seeds=$per_world batch=$batch"
    if [ -f "$out/soak.settings" ] && [ "$(cat "$out/soak.settings")" != "$settings" ]; then
      die "$out holds the batches of another soak ($(cat "$out/soak.settings")); give another --out"
    fi
    printf '%s\n' "$settings" > "$out/soak.settings"
    printf '%s\n' "${jobs[@]}" > "$out/batches.txt"
    # An earlier submission to this folder: refused while it runs, its stuck merge cancelled.
    settleEarlierSubmission "$out/slurm.jobs" "$out" soak batches
    todo=()
    for ((i = 0; i < ${#jobs[@]}; ++i)); do
      [ -s "$(csvOf "${jobs[$i]}")" ] || todo+=($((i + 1)))
    done
    common=(--worlds "$worlds" --seeds "$per_world" --batch "$batch" --out "$out" --bin "$bin")
    quoted=""
    for a in "${common[@]}"; do quoted+=" $(printf '%q' "$a")"; done
    qscript=$(printf '%q' "$script")
    array=""
    dependency=()
    if [ "${#todo[@]}" -gt 0 ]; then
      list=$(ranges "${todo[@]}")
      throttle=""
      if [ "$workers_given" = 1 ]; then throttle="%$workers"; fi
      array=$(sbatch --parsable --array="$list$throttle" --cpus-per-task=1 --job-name=rope_soak \
        --output="$out/slurm_%a.log" --wrap="$qscript --task \${SLURM_ARRAY_TASK_ID}$quoted")
      array=${array%%;*}
      dependency=(--dependency=afterok:"$array")
    fi
    merge=$(sbatch --parsable "${dependency[@]}" --cpus-per-task=1 --job-name=rope_soak_merge \
      --output="$out/merge.log" --wrap="$qscript --merge-only$quoted")
    merge=${merge%%;*}
    printf '%s %s\n' "${array:--}" "$merge" > "$out/slurm.jobs"  # "-": no array this time
    if [ -n "$array" ]; then
      echo "soak: job array $array: ${#todo[@]} of ${#jobs[@]} batches (tasks $list of $out/batches.txt); merge job $merge after it (verdict in $out/merge.log, tables in $out/merged.txt); outputs in $out"
    else
      echo "soak: all ${#jobs[@]} batches have CSVs; merge job $merge (verdict in $out/merge.log); outputs in $out"
    fi
    exit 0 ;;
esac

start=$(date +%s)
worker() {
  local k=$1 i w first n elapsed
  for ((i = k; i < ${#jobs[@]}; i += workers)); do
    read -r w first n <<< "${jobs[$i]}"
    elapsed=$(( $(date +%s) - start ))
    if [ "$budget" -gt 0 ] && [ "$elapsed" -ge "$budget" ]; then break; fi
    if [ -s "$(csvOf "${jobs[$i]}")" ]; then continue; fi  # done by an earlier run of the same soak
    runBatch "${jobs[$i]}" || true
    echo "soak: worker $k: $w seeds $first..$(( first + n - 1 )) done after $(( $(date +%s) - start )) s"
  done
}
pids=()
for ((k = 0; k < workers; ++k)); do worker "$k" & pids+=($!); done
for p in "${pids[@]}"; do wait "$p"; done

csvs=("$out"/*.csv)
if [ ! -e "${csvs[0]}" ]; then echo "soak: no batch finished" >&2; exit 1; fi
verdict=0
mergeAndJudge "${csvs[@]}" || verdict=1
echo "soak: ${#csvs[@]} batches in $(( $(date +%s) - start )) s; tables in $out/merged.txt"
exit "$verdict"
