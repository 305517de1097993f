#!/usr/bin/env bash
# The fuzzers: installs what is missing (clang-14, libFuzzer), builds the libFuzzer harnesses of
# fuzz/ with clang's ASan + UBSan in their own build directory (-DROPE_FUZZ=ON; only rope::sim and
# rope::planner, no PCL or renderer), replays the known crashers of fuzz/regressions/, then runs
# each fuzzer for a fixed time from its committed seed corpus (fuzz/corpus/<fuzzer>) and
# dictionary (fuzz/dict). Prints the executions of every fuzzer; exits non-zero when any of them
# found a crash, a leak, undefined behaviour, an input slower than 25 s, a single allocation above 1 GB or 2 GB in all.
#
# Usage: scripts/fuzz.sh [--no-build] [seconds per fuzzer, default 60] [fuzzer ...]
#   fuzzers: fuzz_scenario fuzz_mesh_ply fuzz_mesh_stl fuzz_mesh_obj fuzz_octomap fuzz_cli fuzz_runs_csv
#            fuzz_delta_model (all)
#   ROPE_FUZZ_RUNS=N   also stop a fuzzer after N executions (default: time only)
#   ROPE_FUZZ_KEEP_GOING=1  do not stop at the first finding: libFuzzer's fork mode, counting
#                      crashes, timeouts and OOMs until the time is up (for the long runs)
#   --no-build         use the fuzzers already built (e.g. two runs side by side)
# Build directory: build-fuzz/, or $ROPE_FUZZ_BUILD_DIR. New corpus entries are kept in
# <build>/fuzz/corpus/<fuzzer>, crashing inputs in <build>/fuzz/artifacts/<fuzzer>/.
set -euo pipefail
cd "$(dirname "$0")/.."
build_it=1
if [ "${1:-}" = "--no-build" ]; then
  build_it=0
  shift
fi
seconds=${1:-60}
shift || true
all=(fuzz_scenario fuzz_mesh_ply fuzz_mesh_stl fuzz_mesh_obj fuzz_octomap fuzz_cli fuzz_runs_csv
     fuzz_delta_model)
if [ $# -gt 0 ]; then fuzzers=("$@"); else fuzzers=("${all[@]}"); fi
runs=${ROPE_FUZZ_RUNS:--1}
build=${ROPE_FUZZ_BUILD_DIR:-build-fuzz}

declare -A dict=([fuzz_scenario]=scenario [fuzz_mesh_ply]=ply [fuzz_mesh_stl]=stl
                 [fuzz_mesh_obj]=obj [fuzz_octomap]=octomap [fuzz_cli]=cli [fuzz_runs_csv]=runs_csv
                 [fuzz_delta_model]=delta_model)
for f in "${fuzzers[@]}"; do
  if [ -z "${dict[$f]:-}" ]; then
    echo "fuzz: unknown fuzzer '$f' (expected one of: ${all[*]})" >&2
    exit 2
  fi
done

if [ "$build_it" = 1 ]; then
  scripts/install-deps.sh
  launcher=()
  if command -v ccache > /dev/null; then
    launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
  fi
  cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DROPE_FUZZ=ON -DROPE_BUILD_TESTS=OFF \
    -DROPE_BUILD_BENCHMARKS=OFF -DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14 \
    "${launcher[@]}" > /dev/null
  cmake --build "$build" -j2 --target rope_fuzzers
fi
export ASAN_SYMBOLIZER_PATH=${ASAN_SYMBOLIZER_PATH:-$(command -v llvm-symbolizer-14 || true)}

failed=()
summary=()
for f in "${fuzzers[@]}"; do
  bin="$build/fuzz/$f"
  work="$build/fuzz/corpus/$f"
  artifacts="$build/fuzz/artifacts/$f"
  log="$build/fuzz/$f.log"
  mkdir -p "$work" "$artifacts"
  # Known crashers first: each must now load or fail cleanly.
  regressions=(fuzz/regressions/"$f"/*)
  if [ -e "${regressions[0]}" ]; then
    if ! "$bin" -rss_limit_mb=2048 -malloc_limit_mb=1024 -timeout=25 "${regressions[@]}" > "$log.regressions" 2>&1; then
      echo "fuzz: $f: a regression input of fuzz/regressions/$f still fails:" >&2
      grep -E "ERROR|SUMMARY|Running|failed" "$log.regressions" | head -20 >&2 || true
      failed+=("$f (regressions)")
    fi
  fi
  echo "fuzz: $f for ${seconds} s${ROPE_FUZZ_RUNS:+ or $runs executions}"
  keep_going=()
  if [ "${ROPE_FUZZ_KEEP_GOING:-0}" = 1 ]; then
    keep_going=(-fork=1 -ignore_crashes=1 -ignore_timeouts=1 -ignore_ooms=1)
  fi
  rc=0
  "$bin" "${keep_going[@]}" -seed="${ROPE_FUZZ_SEED:-1}" -max_total_time="$seconds" -runs="$runs" -rss_limit_mb=2048 -malloc_limit_mb=1024 -timeout=25 \
    -dict="fuzz/dict/${dict[$f]}.dict" -artifact_prefix="$artifacts/" -print_final_stats=1 \
    "$work" "fuzz/corpus/$f" > "$log" 2>&1 || rc=$?
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  if [ -z "$execs" ]; then  # a crash ends the run before the final stats
    execs=$(grep -oE '^#[0-9]+' "$log" | tail -1 | tr -d '#')
  fi
  rate=$(grep -oE '^#[0-9]+.*' "$log" | tail -1 | grep -oE 'exec/s:? [0-9]+' | tr -d ':' || true)
  line="$f: ${execs:-?} executions${rate:+ ($rate)}"
  if [ "${ROPE_FUZZ_KEEP_GOING:-0}" = 1 ]; then
    found=$(grep -oE 'oom/timeout/crash: [0-9]+/[0-9]+/[0-9]+' "$log" | tail -1 || true)
    line="$line, ${found:-oom/timeout/crash: ?}"
    if [ -n "$(ls -A "$artifacts")" ]; then rc=${rc/#0/1}; fi
  fi
  if [ "$rc" -ne 0 ]; then
    line="$line, FAILED (exit $rc, input in $artifacts/)"
    failed+=("$f")
    grep -E "^==[0-9]+==ERROR|SUMMARY|runtime error|rope fuzz check|deadly signal|Test unit written" \
      "$log" | head -10 >&2 || true
  fi
  echo "fuzz: $line"
  summary+=("$line")
done

echo "fuzz: summary"
printf '  %s\n' "${summary[@]}"
if [ ${#failed[@]} -gt 0 ]; then
  echo "fuzz: FAILED: ${failed[*]} (logs in $build/fuzz/*.log)" >&2
  exit 1
fi
