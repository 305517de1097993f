# rope::render alone.
if(ROPE_BUILD_BENCHMARKS)
  rope_add_executable(rope_bench_render SOURCES rope_bench_render.cc
    DEPS rope::render CLI11::CLI11)
endif()
