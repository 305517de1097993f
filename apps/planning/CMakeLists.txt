# The planners (rope::planner, rope::planner_ompl's peers and registry) on rope::sim's planning
# map of a lidar-built OctoMap.
rope_add_executable(rope_plan SOURCES rope_plan.cc
  DEPS rope::sim rope::planner_ompl rope_apps_common CLI11::CLI11 nlohmann_json::nlohmann_json)
# The paper's evaluation: experiments, their statistics, figure panels, verdicts and delta model,
# used by rope_paper and by rope_bench_planner's --fig9.
if(ROPE_BUILD_BENCHMARKS AND ROPE_BUILD_CHARTS)
  add_library(rope_paper_lib STATIC paper_experiments.cc paper_statistics.cc paper_panels.cc
    paper_verdicts.cc paper_json.cc paper_report.cc)
  rope_target_defaults(rope_paper_lib)
  target_include_directories(rope_paper_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(rope_paper_lib
    PUBLIC rope::sim rope::records rope::planner_ompl rope::charts rope_apps_common nlohmann_json::nlohmann_json
    PRIVATE yaml-cpp)
  rope_add_executable(rope_paper SOURCES rope_paper.cc
    DEPS rope_paper_lib rope_build_info rope_apps_common CLI11::CLI11 nlohmann_json::nlohmann_json)
  target_compile_definitions(rope_paper PRIVATE ROPE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
if(ROPE_BUILD_BENCHMARKS)
  # Its flags and methods, the runs and their CSVs, and the reports (tables, OMPL logs, Fig. 9,
  # best-known), each in its own file.
  rope_add_executable(rope_bench_planner SOURCES rope_bench_planner.cc bench_planner_flags.cc
    bench_planner_runs.cc bench_planner_reports.cc
    DEPS rope::sim rope::records rope::planner_ompl rope_build_info rope_apps_common CLI11::CLI11
      nlohmann_json::nlohmann_json)
  target_compile_definitions(rope_bench_planner PRIVATE ROPE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  if(ROPE_BUILD_CHARTS)
    # --fig9: the paper's Fig. 9 drawn with rope::charts (its panels from rope_paper_lib).
    target_link_libraries(rope_bench_planner PRIVATE rope::charts rope_paper_lib)
    target_compile_definitions(rope_bench_planner PRIVATE ROPE_HAVE_CHARTS=1)
  endif()
endif()
