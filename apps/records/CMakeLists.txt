# What the planning apps record (rope_paper, rope_bench_planner): experiment runs and their CSV,
# run stamps, and OMPL benchmark logs for Planner Arena. The namespace stays rope::sim, where
# these types were first published.
rope_add_library(records
  SOURCES src/experiment.cc src/run_stamp.cc src/ompl_benchmark_log.cc
  PUBLIC_DEPS rope::sim)
if(ROPE_BUILD_TESTS)
  add_subdirectory(test)
endif()
