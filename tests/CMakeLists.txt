# Cross-module scenario regressions: worlds flown end to end by rope_fly's library pieces; and the
# installed rope package used by consumer projects.

if(ROPE_BUILD_SIM)
  # rope_fly on a small analytic room: the happy path and every bad-input case, through the binary.
  # Its flights on 2 and 4 threads are labelled concurrency (scripts/sanitize.sh --thread).
  rope_add_test(fly_cli_test SOURCES fly_cli_test.cc DEPS rope::sim nlohmann_json::nlohmann_json
    TIMEOUT 300 CONCURRENCY FlyCli.SameSeedSameFlight FlyCli.FourThreadsFlyTheFlightOfTwo)
  add_dependencies(fly_cli_test rope_fly rope_scenario)
  if(ROPE_BUILD_BENCHMARKS)
    add_dependencies(fly_cli_test rope_bench_fly)
    target_compile_definitions(fly_cli_test PRIVATE ROPE_HAVE_BENCH_FLY=1)
  endif()

  # In the ThreadSanitizer build (scripts/sanitize.sh --thread) only, env1 flown whole by rope_fly
  # on 2 and 4 threads (label concurrency): a mine's map, sweeps and replan beside the room's
  # flights. It lands without contact (exit 0) or the test fails; a Release build flies env1 in
  # fly_regression_test.
  if(ROPE_TSAN)
    foreach(threads 2 4)
      add_test(NAME fly_env1_threads_${threads}
        COMMAND rope_fly --world ${PROJECT_SOURCE_DIR}/worlds/env1.yaml --no-render
          --threads ${threads} --out ${PROJECT_BINARY_DIR}/test_output/fly_env1_threads_${threads})
      set_tests_properties(fly_env1_threads_${threads} PROPERTIES LABELS "scenario;concurrency"
        TIMEOUT 900)
    endforeach()
    set_property(GLOBAL APPEND PROPERTY ROPE_CONCURRENCY_TEST_TARGETS rope_fly)
  endif()

  # env1-3 flown home with fixed seeds: no contact, return cost near the best known, golden renders
  # (tests/golden; ROPE_UPDATE_GOLDEN=1 rewrites them).
  rope_add_test(fly_regression_test SOURCES fly_regression_test.cc
    DEPS rope_fly_outputs rope::planner_ompl TIMEOUT 900)
  target_include_directories(fly_regression_test PRIVATE ${PROJECT_SOURCE_DIR}/render/test)

  # rope_fly's scene.glb and viewer.html (the room of fly_cli_test): the page opened from file://
  # in headless Chromium, its screenshots' colours per layer and timeline state (label browser;
  # skipped, exit 77, where there is no chromium).
  find_program(ROPE_PYTHON3 python3)
  if(ROPE_PYTHON3)
    add_test(NAME viewer_browser_test
      COMMAND ${ROPE_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/viewer_browser_test.py
        --rope-fly $<TARGET_FILE:rope_fly>
        --out ${PROJECT_BINARY_DIR}/test_output/viewer_browser_test)
    set_tests_properties(viewer_browser_test PROPERTIES LABELS browser SKIP_RETURN_CODE 77
      TIMEOUT 600)
  endif()

  # The benchmark's committed maps (worlds/maps) are rope_map's output at this commit: env2's is
  # rebuilt and compared byte for byte, so that a lidar or mapper change comes with new maps and new
  # best-known costs (worlds/best_known/README.md).
  add_test(NAME committed_map_env2
    COMMAND ${CMAKE_COMMAND} -DROPE_MAP=$<TARGET_FILE:rope_map>
      -DWORLD=${PROJECT_SOURCE_DIR}/worlds/env2.yaml
      -DOUT=${PROJECT_BINARY_DIR}/test_output/committed_map/env2
      -DEXPECTED=${PROJECT_SOURCE_DIR}/worlds/maps/env2/map.bt
      -P ${CMAKE_CURRENT_SOURCE_DIR}/committed_map.cmake)
  set_tests_properties(committed_map_env2 PROPERTIES TIMEOUT 300)

  # Public meshes are read, not copied: they live in ROPE_SHARED_DIR/meshes (../shared beside the
  # source tree, as CI lays it out, read only), with their licences and README. A test of one runs
  # shared_mesh.cmake, which reports "skipped: ../shared/meshes not present" (ctest: skipped)
  # where that folder is missing; the environment variable ROPE_SHARED_DIR overrides the cache
  # when ctest or the script is run by hand (ROPE_SHARED_DIR=/nowhere ctest -R shared_mesh).
  set(ROPE_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared" CACHE PATH
    "folder that holds the shared public meshes (meshes/, meshes/subt-tiles/)")
  set(rope_shared_mesh_skip "skipped: \\.\\./shared/meshes not present")

  # The two public mine meshes, as published, flown with only their scenarios' options:
  # GM-KUM's STL is open and inside out, the Pittsburgh mine's COLLADA file is open and tagged
  # with the wrong up axis. Each entry: world|file under meshes/|what the inspection must find.
  foreach(shared "gm-kum|GM-KUM.stl|inside-out" "pittsburgh|pittsburgh_mine.dae|up_axis")
    string(REPLACE "|" ";" shared "${shared}")
    list(GET shared 0 world)
    list(GET shared 1 mesh)
    list(GET shared 2 finding)
    add_test(NAME shared_mesh_${world}
      COMMAND ${CMAKE_COMMAND} -DROPE_MESH=$<TARGET_FILE:rope_mesh>
        -DROPE_SCENARIO=$<TARGET_FILE:rope_scenario> -DROPE_FLY=$<TARGET_FILE:rope_fly>
        -DSHARED_DIR=${ROPE_SHARED_DIR} -DSCENARIO_SHARED_DIR=${PROJECT_SOURCE_DIR}/../shared
        -DMESH_NAME=${mesh} -DWORLD=${PROJECT_SOURCE_DIR}/worlds/${world}.yaml
        -DOUT=${PROJECT_BINARY_DIR}/test_output/shared_mesh/${world} "-DFINDING=${finding}"
        -P ${CMAKE_CURRENT_SOURCE_DIR}/shared_mesh.cmake)
    set_tests_properties(shared_mesh_${world} PROPERTIES TIMEOUT 600 LABELS scenario
      SKIP_REGULAR_EXPRESSION "${rope_shared_mesh_skip}")
  endforeach()

  # The DARPA SubT cave tiles in ROPE_SHARED_DIR/meshes/subt-tiles (their README and licence
  # there; credited in meshes/README.md), each flown with inspect's suggestion by tests/tiles
  # (shared_tile_<name>, labels tiles and shared).
  set(ROPE_SHARED_SUBT_TILES 3way.obj cavecap.obj caveelevation.obj cavestraight02.obj
    cavecorner02.dae)
  add_subdirectory(tiles)

  # Bad input through every binary: damaged meshes and maps, ranges, usage errors, /dev/full, stale
  # outputs.
  rope_add_test(bad_input_cli_test SOURCES bad_input_cli_test.cc
    DEPS rope::sim nlohmann_json::nlohmann_json TIMEOUT 300)
  add_dependencies(bad_input_cli_test rope_world rope_scan rope_map rope_plan rope_fly rope_mesh
    rope_scenario)
  foreach(bench rope_bench_planner rope_bench_fly rope_bench_perception rope_bench_render
      rope_bench_ompl rope_ompl_demo rope_paper)
    if(TARGET ${bench})
      add_dependencies(bad_input_cli_test ${bench})
    endif()
  endforeach()

  # The defect zoo (tests/defect_zoo): label zoo, skipped unless ROPE_DEFECT_ZOO=1.
  add_subdirectory(defect_zoo)
endif()

if(ROPE_BUILD_SIM AND ROPE_BUILD_BENCHMARKS)
  # rope_bench_planner --ompl-log read back by OMPL's ompl_benchmark_statistics.py (ompl-demos)
  # into its SQLite database (skipped with a message where the script or python3 is missing), and
  # --fig9 drawn from a delta sweep.
  find_program(ROPE_OMPL_BENCHMARK_STATISTICS
    NAMES ompl_benchmark_statistics.py ompl_benchmark_statistics
    PATHS /usr/share/ompl/demos)
  find_program(ROPE_PYTHON3 NAMES python3)
  foreach(v ROPE_OMPL_BENCHMARK_STATISTICS ROPE_PYTHON3)
    if(NOT ${v})
      set(${v} "")
    endif()
  endforeach()
  rope_add_test(bench_planner_outputs_test SOURCES bench_planner_outputs_test.cc
    DEPS rope_dep::octomap PNG::PNG TIMEOUT 300)
  target_compile_definitions(bench_planner_outputs_test PRIVATE
    ROPE_OMPL_BENCHMARK_STATISTICS="${ROPE_OMPL_BENCHMARK_STATISTICS}"
    ROPE_PYTHON3="${ROPE_PYTHON3}"
    $<$<BOOL:${ROPE_BUILD_CHARTS}>:ROPE_HAVE_CHARTS=1>)
  add_dependencies(bench_planner_outputs_test rope_bench_planner)
  if(ROPE_BUILD_CHARTS)
    # rope_paper: the quick experiment's charts, verdicts, CSV and OMPL log; shards and merge.
    rope_add_test(paper_outputs_test SOURCES paper_outputs_test.cc
      DEPS rope::sim rope_dep::octomap PNG::PNG nlohmann_json::nlohmann_json TIMEOUT 600)
    target_compile_definitions(paper_outputs_test PRIVATE
      ROPE_OMPL_BENCHMARK_STATISTICS="${ROPE_OMPL_BENCHMARK_STATISTICS}"
      ROPE_PYTHON3="${ROPE_PYTHON3}")
    add_dependencies(paper_outputs_test rope_paper)

    # scripts/paper_slurm.sh and scripts/soak.sh --slurm on a one-node Slurm cluster that the test
    # starts in a temporary folder (label cluster; skipped, exit 77, without Debian's slurm-wlm
    # and munge, scripts/install-cluster-deps.sh, or without root).
    add_test(NAME cluster_slurm_test
      COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cluster_slurm_test.sh ${PROJECT_SOURCE_DIR}
        $<TARGET_FILE_DIR:rope_paper>)
    set_tests_properties(cluster_slurm_test PROPERTIES LABELS cluster SKIP_RETURN_CODE 77
      TIMEOUT 1800)
  endif()
endif()

# --- the installed package ---------------------------------------------------------------------
# `cmake --install` of this build into <build>/test_install, then consumer projects configured,
# built and run against it with find_package(rope): one on rope::planner alone, one on the OMPL
# planner (rope::planner_ompl).
if(ROPE_INSTALL)
  set(ROPE_TEST_PREFIX ${PROJECT_BINARY_DIR}/test_install)
  add_test(NAME rope_install
    COMMAND ${CMAKE_COMMAND} -DPREFIX=${ROPE_TEST_PREFIX} -DBUILD=${PROJECT_BINARY_DIR}
      -DCONFIG=$<CONFIG> -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake_install_fresh.cmake)
  set_tests_properties(rope_install PROPERTIES FIXTURES_SETUP rope_installed TIMEOUT 300)

  set(consumers cmake_consumer_planner)
  if(ROPE_BUILD_OMPL)
    list(APPEND consumers cmake_consumer_ompl)
  endif()
  foreach(c IN LISTS consumers)
    add_test(NAME ${c}
      COMMAND ${CMAKE_CTEST_COMMAND}
        --build-and-test ${CMAKE_CURRENT_SOURCE_DIR}/${c} ${PROJECT_BINARY_DIR}/test_output/${c}
        --build-generator ${CMAKE_GENERATOR}
        --build-makeprogram ${CMAKE_MAKE_PROGRAM}
        --build-options -DCMAKE_PREFIX_PATH=${ROPE_TEST_PREFIX} -DCMAKE_BUILD_TYPE=Release
          -DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER} -DCMAKE_C_COMPILER=${CMAKE_C_COMPILER}
          -DCMAKE_CXX_COMPILER_LAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}
        --test-command ${c})
    set_tests_properties(${c} PROPERTIES FIXTURES_REQUIRED rope_installed TIMEOUT 600)
  endforeach()
endif()

# --- the planner-only configure ----------------------------------------------------------------
# With ROPE_BUILD_SIM, ROPE_BUILD_RENDER and ROPE_BUILD_OMPL off, the configure must need nothing
# but Eigen, nanoflann and GTest: every other package rope has ever asked for is made unfindable
# (CMAKE_DISABLE_FIND_PACKAGE_<name>), so a stray find_package fails this test.
set(ROPE_NOT_FOR_PLANNER ompl PkgConfig octomap dynamicEDT3D assimp yaml-cpp TBB MPI PCL VTK PNG
  CLI11 nlohmann_json benchmark OpenGL)
set(disable_args)
foreach(p IN LISTS ROPE_NOT_FOR_PLANNER)
  list(APPEND disable_args -DCMAKE_DISABLE_FIND_PACKAGE_${p}=ON)
endforeach()
add_test(NAME configure_planner_only
  COMMAND ${CMAKE_COMMAND} -S ${PROJECT_SOURCE_DIR}
    -B ${PROJECT_BINARY_DIR}/test_output/configure_planner_only
    -DROPE_BUILD_SIM=OFF -DROPE_BUILD_RENDER=OFF -DROPE_BUILD_OMPL=OFF ${disable_args})
set_tests_properties(configure_planner_only PROPERTIES TIMEOUT 300)
