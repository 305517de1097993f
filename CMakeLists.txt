cmake_minimum_required(VERSION 3.25)
# C is needed: PCL 1.13 pulls VTK, whose MPI targets need MPI::MPI_C.
project(rope VERSION 0.1.0
  DESCRIPTION "RRT-Rope planner and underground stope simulation harness"
  LANGUAGES C CXX)

option(ROPE_WERROR "Treat compiler warnings as errors" OFF)
option(ROPE_BUILD_TESTS "Build the unit and scenario tests" ON)
option(ROPE_BUILD_BENCHMARKS "Build the benchmark binaries" ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Every executable lands in <build>/bin, every library in <build>/lib.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(RopeTargets)
include(RopeSanitizers)
include(RopeDependencies)

if(ROPE_BUILD_TESTS)
  include(CTest)
  include(RopeTesting)
endif()

add_subdirectory(planner)
add_subdirectory(sim)
add_subdirectory(render)
if(ROPE_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(ROPE_FUZZ)
  add_subdirectory(fuzz)
endif()
