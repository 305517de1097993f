# The OMPL-side binaries: a demo in the manner of OMPL's demos, and the benchmark against
# RRTConnect + PathSimplifier::simplifyMax on OMPL's own spaces. Both land in <build>/bin.
rope_add_executable(rope_ompl_demo SOURCES rrt_rope_demo.cc DEPS rope::planner_ompl Eigen3::Eigen)
if(ROPE_BUILD_BENCHMARKS)
  rope_add_executable(rope_bench_ompl SOURCES rope_bench_ompl.cc
    DEPS rope::planner_ompl Eigen3::Eigen)
endif()
