# The rope_* binaries that need the simulation. Each lands in <build>/bin.

# --- worlds ------------------------------------------------------------------------------------
rope_add_executable(rope_world SOURCES rope_world.cc DEPS rope::sim_worldgen CLI11::CLI11)
rope_add_executable(rope_scenario SOURCES rope_scenario.cc
  DEPS rope::sim CLI11::CLI11 nlohmann_json::nlohmann_json)
rope_add_executable(rope_mesh SOURCES rope_mesh.cc
  DEPS rope::sim CLI11::CLI11 nlohmann_json::nlohmann_json)

# --- perception --------------------------------------------------------------------------------
rope_add_executable(rope_scan SOURCES rope_scan.cc DEPS rope::sim_cloud CLI11::CLI11)
rope_add_executable(rope_map SOURCES rope_map.cc
  DEPS rope::sim_cloud CLI11::CLI11 nlohmann_json::nlohmann_json)
if(ROPE_BUILD_BENCHMARKS)
  rope_add_executable(rope_bench_perception SOURCES rope_bench_perception.cc
    DEPS rope::sim rope_dep::bullet TBB::tbb CLI11::CLI11 nlohmann_json::nlohmann_json)
  target_compile_definitions(rope_bench_perception PRIVATE ROPE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

# --- the build's commit, for the benchmark outputs' stamps ------------------------------------
# Regenerated at every build (the file changes only when the commit does).
set(ROPE_BUILD_INFO_CC ${PROJECT_BINARY_DIR}/generated/build_info.cc)
add_custom_target(rope_build_info_gen
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUT=${ROPE_BUILD_INFO_CC}
    -P ${PROJECT_SOURCE_DIR}/cmake/RopeGitDescribe.cmake
  BYPRODUCTS ${ROPE_BUILD_INFO_CC}
  COMMENT "git describe for the build stamp")
add_library(rope_build_info STATIC ${ROPE_BUILD_INFO_CC})
add_dependencies(rope_build_info rope_build_info_gen)
rope_target_defaults(rope_build_info)
target_include_directories(rope_build_info PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

# --- planning ----------------------------------------------------------------------------------
rope_add_executable(rope_plan SOURCES rope_plan.cc
  DEPS rope::sim rope::planner_ompl CLI11::CLI11 nlohmann_json::nlohmann_json)
# The paper's evaluation (issue #11): experiments, charts and verdicts, used by rope_paper and
# by rope_bench_planner's --fig9.
if(ROPE_BUILD_BENCHMARKS AND ROPE_BUILD_CHARTS)
  add_library(rope_paper_lib STATIC paper_experiments.cc paper_report.cc)
  rope_target_defaults(rope_paper_lib)
  target_include_directories(rope_paper_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(rope_paper_lib
    PUBLIC rope::sim rope::planner_ompl rope::charts nlohmann_json::nlohmann_json
    PRIVATE yaml-cpp)
  rope_add_executable(rope_paper SOURCES rope_paper.cc
    DEPS rope_paper_lib rope_build_info CLI11::CLI11 nlohmann_json::nlohmann_json)
  target_compile_definitions(rope_paper PRIVATE ROPE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
if(ROPE_BUILD_BENCHMARKS)
  rope_add_executable(rope_bench_planner SOURCES rope_bench_planner.cc
    DEPS rope::sim rope::planner_ompl rope_build_info CLI11::CLI11 nlohmann_json::nlohmann_json)
  target_compile_definitions(rope_bench_planner PRIVATE ROPE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  if(ROPE_BUILD_CHARTS)
    # --fig9: the paper's Fig. 9 drawn with rope::charts (its panels from rope_paper_lib).
    target_link_libraries(rope_bench_planner PRIVATE rope::charts rope_paper_lib)
    target_compile_definitions(rope_bench_planner PRIVATE ROPE_HAVE_CHARTS=1)
  endif()
endif()

# --- flight (lead) -----------------------------------------------------------------------------
# The closed-loop scenario: rope_fly and the output writer it shares with tests/.
add_library(rope_fly_outputs STATIC fly_outputs.cc)
rope_target_defaults(rope_fly_outputs)
target_include_directories(rope_fly_outputs PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rope_fly_outputs
  PUBLIC rope::sim rope::sim_cloud rope::render nlohmann_json::nlohmann_json
  PRIVATE rope_dep::octomap)
rope_add_executable(rope_fly SOURCES rope_fly.cc
  DEPS rope_fly_outputs rope::planner_ompl CLI11::CLI11)

# --- flybench ----------------------------------------------------------------------------------
if(ROPE_BUILD_BENCHMARKS)
  rope_add_executable(rope_bench_fly SOURCES rope_bench_fly.cc
    DEPS rope_fly_outputs rope::planner_ompl CLI11::CLI11 nlohmann_json::nlohmann_json)
  target_compile_definitions(rope_bench_fly PRIVATE ROPE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    ROPE_BINARY_DIR="${PROJECT_BINARY_DIR}")
endif()
