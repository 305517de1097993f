# Cross-module scenario regressions: worlds flown end to end by rope_fly's library pieces.

# rope_fly on a small analytic room: the happy path and every bad-input case, through the binary.
rope_add_test(fly_cli_test SOURCES fly_cli_test.cc DEPS rope::sim nlohmann_json::nlohmann_json
  TIMEOUT 300)
add_dependencies(fly_cli_test rope_fly)
if(ROPE_BUILD_BENCHMARKS)
  add_dependencies(fly_cli_test rope_bench_fly)
  target_compile_definitions(fly_cli_test PRIVATE ROPE_HAVE_BENCH_FLY=1)
endif()

# env1-3 flown home with fixed seeds: no contact, return cost near the best known, golden renders
# (tests/golden; ROPE_UPDATE_GOLDEN=1 rewrites them).
rope_add_test(fly_regression_test SOURCES fly_regression_test.cc
  DEPS rope_fly_outputs rope::planner_ompl TIMEOUT 900)
target_include_directories(fly_regression_test PRIVATE ${PROJECT_SOURCE_DIR}/render/test)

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

# Issue #10 through every binary: damaged meshes and maps, ranges, usage errors, /dev/full, stale
# outputs.
rope_add_test(bad_input_cli_test SOURCES bad_input_cli_test.cc
  DEPS rope::sim nlohmann_json::nlohmann_json TIMEOUT 300)
add_dependencies(bad_input_cli_test rope_world rope_scan rope_map rope_plan rope_fly)
foreach(bench rope_bench_planner rope_bench_fly rope_bench_perception rope_bench_render)
  if(TARGET ${bench})
    add_dependencies(bad_input_cli_test ${bench})
  endif()
endforeach()
