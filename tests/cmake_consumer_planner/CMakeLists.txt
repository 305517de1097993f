# A project that uses the installed rope::planner alone (tests/CMakeLists.txt builds it against
# a `cmake --install` of the build, under ctest).
cmake_minimum_required(VERSION 3.25)
project(rope_consumer_planner LANGUAGES CXX)

find_package(rope 0.1 REQUIRED COMPONENTS planner)
if(TARGET rope::planner_ompl OR TARGET rope::sim OR TARGET rope::render)
  message(FATAL_ERROR "find_package(rope COMPONENTS planner) imported more than rope::planner")
endif()

add_executable(cmake_consumer_planner main.cc)
target_link_libraries(cmake_consumer_planner PRIVATE rope::planner)
