# rope::sim's lidar, point clouds and maps.
rope_add_executable(rope_scan SOURCES rope_scan.cc
  DEPS rope::sim_cloud rope_apps_common CLI11::CLI11)
rope_add_executable(rope_map SOURCES rope_map.cc
  DEPS rope::sim_cloud rope_apps_common CLI11::CLI11 nlohmann_json::nlohmann_json)
if(ROPE_BUILD_BENCHMARKS)
  rope_add_executable(rope_bench_perception SOURCES rope_bench_perception.cc
    DEPS rope::sim rope_apps_common rope_dep::bullet TBB::tbb CLI11::CLI11
      nlohmann_json::nlohmann_json)
  target_compile_definitions(rope_bench_perception PRIVATE ROPE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
