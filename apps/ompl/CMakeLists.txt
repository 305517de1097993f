# rope::planner_ompl alone: a demo in the manner of OMPL's demos, and the benchmark against
# RRTConnect + PathSimplifier::simplifyMax on OMPL's own spaces (box_worlds.h, shared with
# planner/ompl/test).
rope_add_executable(rope_ompl_demo SOURCES rrt_rope_demo.cc DEPS rope::planner_ompl Eigen3::Eigen)
if(ROPE_BUILD_BENCHMARKS)
  rope_add_executable(rope_bench_ompl SOURCES rope_bench_ompl.cc
    DEPS rope::planner_ompl Eigen3::Eigen)
endif()
