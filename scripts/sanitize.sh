#!/usr/bin/env bash
# The sanitizer suite: installs what is missing, builds rope with AddressSanitizer (and
# LeakSanitizer) + UndefinedBehaviorSanitizer, float-cast-overflow included, every report fatal
# (-DROPE_SANITIZE=ON, cmake/RopeSanitizers.cmake), in its own build directory, and runs the tests
# with ctest. The suppressions of tests/sanitizers/ (third-party leaks only) are compiled into
# every binary, so a plain `ctest --test-dir build-sanitize` in that directory behaves the same.
#
# Usage: scripts/sanitize.sh [--unit | --thread] [extra ctest arguments, e.g. -R Scenario]
#   --unit   the module unit tests only (ctest label `unit`: planner/, sim/, render/ test/), not the
#            scenario regressions of tests/ (what CI runs, to fit its time); builds only the
#            target rope_unit_tests (those tests and the binaries they run). It leaves out the
#            unit tests of $ROPE_SANITIZE_EXCLUDE (a ctest -E regex; set it empty to run them):
#            by default the seven longest, each a larger run of code that a shorter test of the
#            same suite runs under the sanitizers too (flights in a room with heavy noise, round a
#            U; the lidar's exact ranges on a sphere and a cylinder; the deeper stopes' scenario
#            points); in one measured run they were about half of the tests' time. Release runs
#            them all.
#   --thread ThreadSanitizer instead (-DROPE_SANITIZE=thread), every report fatal (halt_on_error,
#            exit code 66), oneTBB replaced by the plain threads of tests/sanitizers/tsan_tbb (TSan
#            cannot see the synchronisation of Debian's uninstrumented libtbb); builds only the
#            target rope_concurrency_tests and runs the tests labelled `concurrency`: the lidar,
#            the mapper, the planning map and the mesh world on several threads, and whole room
#            flights on 2 and 4 threads (the map inserted alongside the next sweep), through the
#            library and through rope_fly. Build directory: build-tsan/, or $ROPE_TSAN_BUILD_DIR.
# Build directory: build-sanitize/, or $ROPE_SANITIZE_BUILD_DIR. Compiler: $CXX, else clang++-14
# when it is installed (it compiles a sanitized file in about three quarters of g++'s time), else
# g++. Optimisation: -O1 (ROPE_SANITIZE_OPTIMIZE in cmake/RopeSanitizers.cmake).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
build=${ROPE_SANITIZE_BUILD_DIR:-build-sanitize}
sanitize=ON
select=()
target=()
if [ "${1:-}" = "--thread" ]; then
  shift
  build=${ROPE_TSAN_BUILD_DIR:-build-tsan}
  sanitize=thread
  select=(-L '^concurrency$')
  target=(--target rope_concurrency_tests)  # those tests and the binaries they run
elif [ "${1:-}" = "--unit" ]; then
  shift
  select=(-L '^unit$')
  target=(--target rope_unit_tests)  # those tests and the binaries they run, nothing else
  long='FlightFaults\.HeavyNoiseAndRayDropout|FlightLeftRegion\.TheScenarioAsWrittenFliesRoundTheU'
  long+='|LidarOracle\.(SphereRangesExact|CylinderRangesExactAndNearAnalytic)'
  long+='|Committed/Worlds\.ScenarioPointsRouteAndShortestReturn/stope_depth_(60|120|200)'
  exclude=${ROPE_SANITIZE_EXCLUDE-$long}
  if [ -n "$exclude" ]; then select+=(-E "$exclude"); fi
fi
compiler=()
cxx=${CXX:-}
if [ -z "$cxx" ] && command -v clang++-14 > /dev/null; then cxx=clang++-14; fi
if [ -n "$cxx" ] && [ ! -f "$build/CMakeCache.txt" ]; then
  compiler=(-DCMAKE_CXX_COMPILER="$cxx")
  # clang's C compiler beside clang++ (cmake reads $CC itself otherwise).
  case "$cxx" in *clang++*) compiler+=(-DCMAKE_C_COMPILER="${CC:-${cxx/clang++/clang}}") ;; esac
fi
launcher=()
if command -v ccache > /dev/null; then
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
fi
start=$(date +%s)
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DROPE_WERROR=ON -DROPE_SANITIZE=$sanitize \
  -DROPE_BUILD_BENCHMARKS=OFF "${compiler[@]}" "${launcher[@]}" > /dev/null
cmake --build "$build" -j2 "${target[@]}"
built=$(date +%s)
# The sanitizers' default options are compiled in; these only make sure a report is readable.
export ASAN_SYMBOLIZER_PATH=${ASAN_SYMBOLIZER_PATH:-$(command -v llvm-symbolizer-14 || true)}
if [ "$sanitize" = thread ] && [ -n "$ASAN_SYMBOLIZER_PATH" ]; then
  # TSan reads the symbolizer from its options only; they add to the compiled-in ones.
  export TSAN_OPTIONS="external_symbolizer_path=$ASAN_SYMBOLIZER_PATH ${TSAN_OPTIONS:-}"
fi
ctest --test-dir "$build" --output-on-failure -j2 "${select[@]}" "$@"
end=$(date +%s)
echo "sanitize: build $((built - start)) s, tests $((end - built)) s"
