cmake_minimum_required(VERSION 3.25)
# C is needed: PCL 1.13 pulls VTK, whose MPI targets need MPI::MPI_C.
project(rope VERSION 0.1.0
  DESCRIPTION "RRT-Rope planner and underground stope simulation harness"
  LANGUAGES C CXX)

option(ROPE_WERROR "Treat compiler warnings as errors" OFF)
option(ROPE_BUILD_TESTS "Build the unit and scenario tests" ON)
option(ROPE_BUILD_BENCHMARKS "Build the benchmark binaries" ON)
# The parts. With all three OFF only rope::planner is built, and the configure needs Eigen and
# nanoflann (and GTest for the tests) and nothing else.
option(ROPE_BUILD_OMPL "Build rope::planner_ompl (RRT-Rope for OMPL, the OMPL peers, the registry)" ON)
option(ROPE_BUILD_SIM "Build rope::sim (Bullet, OctoMap, PCL, assimp) and its binaries" ON)
option(ROPE_BUILD_RENDER "Build rope::render (OSMesa, cairo, libpng)" ON)
# The charts (PLplot) go with the simulation by default, so that the planner-only build needs
# nothing more.
option(ROPE_BUILD_CHARTS "Build rope::charts (PLplot PNG charts of the benchmarks)" ${ROPE_BUILD_SIM})
option(ROPE_INSTALL "Generate install rules and the rope CMake package (find_package(rope))" ON)

# rope_fly renders its report and every sim binary picks its planner from the registry, which
# lives with the OMPL peers.
if(ROPE_BUILD_SIM AND NOT (ROPE_BUILD_RENDER AND ROPE_BUILD_OMPL))
  message(FATAL_ERROR "ROPE_BUILD_SIM=ON needs ROPE_BUILD_RENDER=ON and ROPE_BUILD_OMPL=ON "
    "(got ROPE_BUILD_RENDER=${ROPE_BUILD_RENDER}, ROPE_BUILD_OMPL=${ROPE_BUILD_OMPL}): the sim "
    "binaries render and use the planner registry of rope::planner_ompl")
endif()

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
if(ROPE_INSTALL)
  include(RopeInstall)
endif()

if(ROPE_BUILD_TESTS)
  include(CTest)
  include(RopeTesting)
endif()

add_subdirectory(planner)
if(ROPE_BUILD_SIM)
  add_subdirectory(sim)
endif()
if(ROPE_BUILD_RENDER)
  add_subdirectory(render)
endif()
if(ROPE_BUILD_CHARTS)
  add_subdirectory(charts)
endif()
# The binaries, grouped by what they compose (apps/README.md).
add_subdirectory(apps)
if(ROPE_BUILD_TESTS)
  add_subdirectory(tests)
  # Every test labelled `unit` and the binaries they run, and nothing else.
  get_property(rope_unit_test_targets GLOBAL PROPERTY ROPE_UNIT_TEST_TARGETS)
  add_custom_target(rope_unit_tests)
  add_dependencies(rope_unit_tests ${rope_unit_test_targets})
  # The binaries of the tests labelled `concurrency` (rope_add_test's CONCURRENCY) and what they
  # run: what scripts/sanitize.sh --thread builds under ThreadSanitizer.
  get_property(rope_concurrency_test_targets GLOBAL PROPERTY ROPE_CONCURRENCY_TEST_TARGETS)
  add_custom_target(rope_concurrency_tests)
  if(rope_concurrency_test_targets)
    add_dependencies(rope_concurrency_tests ${rope_concurrency_test_targets})
  endif()
endif()
if(ROPE_INSTALL)
  rope_install_package()
endif()
if(ROPE_FUZZ)
  add_subdirectory(fuzz)
endif()
