# A project that uses RRT-Rope as an OMPL planner from the installed rope::planner_ompl
# (tests/CMakeLists.txt builds it against a `cmake --install` of the build, under ctest).
cmake_minimum_required(VERSION 3.25)
project(rope_consumer_ompl LANGUAGES CXX)

find_package(rope 0.1 REQUIRED COMPONENTS planner_ompl)

add_executable(cmake_consumer_ompl main.cc)
target_link_libraries(cmake_consumer_ompl PRIVATE rope::planner_ompl)
