#!/usr/bin/env bash
# scripts/paper_slurm.sh and scripts/soak.sh --slurm on a one-node Slurm cluster started here from
# Debian's packages (slurm-wlm, munge; scripts/install-cluster-deps.sh), in a temporary folder:
# munged with its own key, socket and pid file, slurmctld and slurmd on 127.0.0.1 with their own
# ports, state, spool and logs, as root. Each script's job array and dependent merge must give
# the outputs of one process (every column but timings), and a submission after a failed task
# must rerun that task only. Skipped (exit 77) where the packages are missing or not root.
# Usage: cluster_slurm_test.sh SOURCE_DIR BIN_DIR
set -Eeuo pipefail
trap 'echo "FAIL: line $LINENO: $BASH_COMMAND (exit $?)"' ERR
src=$(cd "$1" && pwd)
bindir=$(cd "$2" && pwd)
skip() { echo "skipped: $*"; exit 77; }
for c in munged munge slurmctld slurmd sbatch scontrol sinfo scancel python3; do
  command -v "$c" > /dev/null ||
    skip "$c not found (Debian's slurm-wlm and munge: scripts/install-cluster-deps.sh)"
done
[ "$(id -u)" = 0 ] || skip "the one-node cluster runs its daemons as root"
for b in rope_paper rope_bench_fly; do
  [ -x "$bindir/$b" ] || { echo "FAIL: $bindir/$b is not built"; exit 1; }
done

start=$(date +%s)
say() { echo "[$(( $(date +%s) - start )) s] $*"; }
tmp=$(mktemp -d /tmp/rope_cluster.XXXXXX)
pids=()   # what this test started, stopped in reverse order at the end
job_ids=()   # the jobs it submitted, cancelled first
cleanup() {
  local rc=$? k p
  for j in "${job_ids[@]}"; do scancel "$j" 2> /dev/null || true; done
  [ "${#job_ids[@]}" = 0 ] || sleep 1
  for ((k = ${#pids[@]} - 1; k >= 0; --k)); do
    p=${pids[$k]}
    kill "$p" 2> /dev/null || true
    for _ in $(seq 50); do kill -0 "$p" 2> /dev/null || break; sleep 0.1; done
    kill -9 "$p" 2> /dev/null || true
  done
  if [ "$rc" != 0 ]; then
    echo "--- logs of the failed run ($tmp kept) ---"
    for f in "$tmp"/log/*; do echo "== $f"; tail -n 20 "$f"; done
  else
    rm -rf "$tmp"
  fi
}
trap cleanup EXIT
trap 'exit 143' TERM INT  # through cleanup
fail() { echo "FAIL: $*"; exit 1; }

# --- munged, slurmctld and slurmd on 127.0.0.1 ---------------------------------------------------
source "$src/scripts/lib/one_node_cluster.sh"
# Eight ports from one drawn by the pid, past any range that something here already listens on
# (another test's cluster, scripts/local_cluster.sh).
port=$(( 21000 + ($$ % 1000) * 8 ))
if command -v ss > /dev/null; then
  for _ in $(seq 100); do
    [ -z "$(ss -Hltn "sport >= :$port and sport <= :$(( port + 7 ))")" ] && break
    port=$(( port + 8 > 28992 ? 21000 : port + 8 ))
  done
fi
startOneNodeCluster "$tmp" "$port" 2 0
say "one-node cluster up (slurmctld port $port)"

# Job $1's record (empty if the controller does not know it), captured whole before any grep.
jobInfo() { scontrol show job "$1" 2> /dev/null || true; }
# The state of job $1 (an array: every task's, one per line).
jobStates() { grep -o 'JobState=[A-Z_]*' <<< "$(jobInfo "$1")" | sort -u || true; }
# Waits until job $1 is COMPLETED, failing on any end but that or after $2 s.
waitCompleted() {
  local j=$1 limit=$2 t0 s
  t0=$(date +%s)
  while :; do
    s=$(jobStates "$j")
    [ "$s" = JobState=COMPLETED ] && return 0
    if grep -Eq 'FAILED|CANCELLED|TIMEOUT|NODE_FAIL|OUT_OF_MEMORY|BOOT_FAIL|DEADLINE' <<< "$s"; then
      fail "job $j ended: $s"
    fi
    if grep -q 'Reason=DependencyNeverSatisfied' <<< "$(jobInfo "$j")"; then
      fail "job $j waits for a dependency that failed"
    fi
    [ $(( $(date +%s) - t0 )) -lt "$limit" ] || fail "job $j not done after $limit s: $s"
    sleep 1
  done
}
# The job ids in a submission's last line (before it, a line may name a cancelled merge job):
# "job array A: ... merge job M ...".
arrayOf() { tail -n 1 <<< "$1" | sed -n 's/.*job array \([0-9]*\).*/\1/p'; }
mergeOf() { tail -n 1 <<< "$1" | sed -n 's/.*merge job \([0-9]*\).*/\1/p'; }
# Keeps the ids of a submission's line for the cleanup.
submitted() { job_ids+=($(arrayOf "$1") $(mergeOf "$1")); }

# --- rope_paper in 3 shards ---------------------------------------------------------------------
paper_flags=(--quick --worlds env2 --seeds 2)
line=$("$src/scripts/paper_slurm.sh" --bin "$bindir/rope_paper" --shards 3 --out "$tmp/paper" "${paper_flags[@]}")
submitted "$line"
echo "$line"
grep -q "3 of 3 shards (tasks 1-3)" <<< "$line" || fail "paper_slurm: unexpected submission line"
grep -q "outputs in $tmp/paper" <<< "$line" || fail "paper_slurm does not name the output folder"
paper_array=$(arrayOf "$line")
paper_merge=$(mergeOf "$line")
[ -n "$paper_array" ] && [ -n "$paper_merge" ] || fail "paper_slurm printed no job ids"
grep -q "Dependency=afterok:${paper_array}" <<< "$(jobInfo "$paper_merge")" ||
  fail "the merge job does not wait for the array (afterok:$paper_array)"
# Meanwhile the same experiment as one process, here.
"$bindir/rope_paper" "${paper_flags[@]}" --out "$tmp/paper_one" > "$tmp/log/paper_one.log" 2>&1 ||
  fail "rope_paper as one process failed"
waitCompleted "$paper_array" 600
waitCompleted "$paper_merge" 600
say "paper: array $paper_array and merge $paper_merge completed"

# runs.csv of the merge against one process's: the same records in the same order, every column
# but the timings; the runs stopped by a time budget are compared by name (their costs depend on
# the time, as in tests/paper_outputs_test.cc).
comparePaper() {
  python3 - "$tmp/paper_one/runs.csv" "$1" << 'EOF'
import csv, sys
a = list(csv.reader(open(sys.argv[1])))
b = list(csv.reader(open(sys.argv[2])))
assert a[0] == b[0], "headers differ"
assert len(a) == len(b), f"{len(a) - 1} runs in one process, {len(b) - 1} merged"
assert len(a) > 40, f"only {len(a) - 1} runs"
timing = {"find_s", "shorten_s", "total_s"}
for ra, rb in zip(a[1:], b[1:]):
    budgeted = ra[3] == "budget_s"
    for k, col in enumerate(a[0]):
        if k >= 6 and (budgeted or col in timing):
            continue
        assert ra[k] == rb[k], f"{col}: {ra[k]} != {rb[k]}\n{ra}\n{rb}"
print(f"paper: {len(a) - 1} runs, the same as one process's")
EOF
}
comparePaper "$tmp/paper/runs.csv" || fail "the merged runs.csv is not one process's"
[ -f "$tmp/paper/verdicts.json" ] || fail "the merge wrote no verdicts.json"

# A shard lost (as a failed task leaves it): the same command reruns that shard only.
rm -rf "$tmp/paper/shards/2" "$tmp/paper/runs.csv"
before=$(stat -c %Y "$tmp/paper/shards/1/shard.json" "$tmp/paper/shards/3/shard.json")
line=$("$src/scripts/paper_slurm.sh" --bin "$bindir/rope_paper" --shards 3 --out "$tmp/paper" "${paper_flags[@]}")
submitted "$line"
echo "$line"
grep -q "1 of 3 shards (tasks 2)" <<< "$line" || fail "paper_slurm did not resubmit shard 2 alone"
waitCompleted "$(arrayOf "$line")" 600
waitCompleted "$(mergeOf "$line")" 600
[ "$(stat -c %Y "$tmp/paper/shards/1/shard.json" "$tmp/paper/shards/3/shard.json")" = "$before" ] ||
  fail "shards 1 and 3 ran again"
comparePaper "$tmp/paper/runs.csv" || fail "the merged runs.csv after the rerun is not one process's"
# Other settings in the same folder are refused before anything is submitted.
if "$src/scripts/paper_slurm.sh" --bin "$bindir/rope_paper" --shards 2 --out "$tmp/paper" --quick \
    > "$tmp/log/paper_other.log" 2>&1; then
  fail "paper_slurm accepted another experiment's folder"
fi
grep -q "another experiment" "$tmp/log/paper_other.log" || fail "paper_slurm: $(cat "$tmp/log/paper_other.log")"
say "paper: the lost shard alone ran again; other settings refused"

# --- the soak: env1 and env2, 2 seeds each, in 2 batches --------------------------------------------
# Its first submission goes through a wrapper that fails env2's batch once (a task that did not
# run): the merge then waits for ever, and the same command cancels it and reruns env2's batch.
cat > "$tmp/flaky_bench_fly" << EOF
#!/usr/bin/env bash
for a in "\$@"; do
  if [ "\$a" = env2 ] && [ ! -e "$tmp/flaky.done" ]; then
    touch "$tmp/flaky.done"
    echo "flaky_bench_fly: env2 fails once" >&2
    exit 3
  fi
done
exec "$bindir/rope_bench_fly" "\$@"
EOF
chmod +x "$tmp/flaky_bench_fly"
soak=(--worlds env1,env2 --seeds 2 --batch 2 --out "$tmp/soak")
line=$("$src/scripts/soak.sh" --slurm "${soak[@]}" --bin "$tmp/flaky_bench_fly")
submitted "$line"
echo "$line"
grep -q "2 of 2 batches (tasks 1-2 of" <<< "$line" || fail "soak.sh --slurm: unexpected submission line"
grep -q "outputs in $tmp/soak" <<< "$line" || fail "soak.sh --slurm does not name the output folder"
soak_array=$(arrayOf "$line")
soak_merge=$(mergeOf "$line")
[ -n "$soak_array" ] && [ -n "$soak_merge" ] || fail "soak.sh --slurm printed no job ids"
grep -q "Dependency=afterok:${soak_array}" <<< "$(jobInfo "$soak_merge")" ||
  fail "the soak's merge does not wait for its array"
# Meanwhile the same flights as one process, here, in the background.
"$bindir/rope_bench_fly" --seeds 2 --worlds env1,env2 --threads 1 --csv "$tmp/soak_one.csv" \
  > "$tmp/log/soak_one.log" 2>&1 &
one_pid=$!
pids+=("$one_pid")
for _ in $(seq 600); do
  grep -Eq 'PENDING|RUNNING|CONFIGURING|COMPLETING' <<< "$(jobStates "$soak_array")" || break
  sleep 1
done
grep -q FAILED <<< "$(jobStates "$soak_array")" || fail "env2's batch did not fail: $(jobStates "$soak_array")"
# The scheduler's next pass gives the reason.
for _ in $(seq 60); do
  grep -q 'Reason=DependencyNeverSatisfied' <<< "$(jobInfo "$soak_merge")" && break
  sleep 1
done
grep -q 'JobState=PENDING Reason=DependencyNeverSatisfied' <<< "$(jobInfo "$soak_merge")" ||
  fail "the merge does not wait on the failed array: $(grep JobState <<< "$(jobInfo "$soak_merge")")"
[ -s "$tmp/soak/env1_seed1.csv" ] && [ ! -e "$tmp/soak/env2_seed1.csv" ] ||
  fail "after the failed task: $(ls "$tmp/soak")"
say "soak: env2's batch failed, the merge waits on it"
before=$(stat -c %Y "$tmp/soak/env1_seed1.csv")
line=$("$src/scripts/soak.sh" --slurm "${soak[@]}" --bin "$tmp/flaky_bench_fly")
submitted "$line"
echo "$line"
grep -q "cancelled the earlier merge job $soak_merge" <<< "$line" || fail "the stuck merge was not cancelled"
grep -q "1 of 2 batches (tasks 2 of" <<< "$line" || fail "soak.sh --slurm did not resubmit batch 2 alone"
[ "$(mergeOf "$line")" != "$soak_merge" ] || fail "the resubmission names the cancelled merge"
waitCompleted "$(arrayOf "$line")" 900
waitCompleted "$(mergeOf "$line")" 300
[ "$(stat -c %Y "$tmp/soak/env1_seed1.csv")" = "$before" ] || fail "env1's batch ran again"
say "soak: batch 2 alone ran again and the merge completed"
wait "$one_pid" || fail "rope_bench_fly as one process failed"

# The batches' CSVs against one process's, every column but the timings; the merged totals the
# same as the one process's CSV merged.
python3 - "$tmp/soak_one.csv" "$tmp/soak/env1_seed1.csv" "$tmp/soak/env2_seed1.csv" << 'EOF' ||
import csv, sys
one = list(csv.reader(open(sys.argv[1])))
header = one[0]
batches = []
for f in sys.argv[2:]:
    rows = list(csv.reader(open(f)))
    assert rows[0] == header, f"{f}: another header"
    batches += rows[1:]
timing = {"find_s", "shorten_s", "wall_s", "real_time_factor", "lidar_s", "mapping_s",
          "planning_map_s", "planning_s", "truth_s", "render_s", "outputs_s", "rss_mb"}
keep = [k for k, c in enumerate(header) if c not in timing]
key = lambda r: (r[header.index("world")], int(r[header.index("seed")]))
a = sorted(one[1:], key=key)
b = sorted(batches, key=key)
assert len(a) == 4, f"{len(a)} flights in one process"
assert [key(r) for r in a] == [key(r) for r in b], f"{[key(r) for r in a]} != {[key(r) for r in b]}"
for ra, rb in zip(a, b):
    for k in keep:
        assert ra[k] == rb[k], f"{key(ra)} {header[k]}: {ra[k]} != {rb[k]}"
print("soak: 4 flights, the same as one process's")
EOF
  fail "the soak's batches are not one process's flights"
"$bindir/rope_bench_fly" --merge "$tmp/soak_one.csv" > "$tmp/soak_one_merged.txt"
one_totals=$(grep '^all worlds:' "$tmp/soak_one_merged.txt")
merged_totals=$(grep '^all worlds:' "$tmp/soak/merged.txt")
[ -n "$one_totals" ] && [ "$one_totals" = "$merged_totals" ] ||
  fail "merged totals '$merged_totals', one process's '$one_totals'"
echo "$merged_totals"
say "PASSED"
