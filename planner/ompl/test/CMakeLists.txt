# RRTRope and ropeShortcutPath on OMPL's own spaces and checkers (box_worlds.h).
rope_add_test(planner_ompl_rrt_rope_test SOURCES rrt_rope_test.cc
  DEPS rope::planner_ompl Eigen3::Eigen TIMEOUT 300)
# RRTRope's default against its fast settings on the planner library's analytic worlds
# (planner/test/test_worlds.h).
rope_add_test(planner_ompl_rrt_rope_default_test SOURCES rrt_rope_default_test.cc
  DEPS rope::planner_ompl Eigen3::Eigen TIMEOUT 600)
target_include_directories(planner_ompl_rrt_rope_default_test PRIVATE
  ${PROJECT_SOURCE_DIR}/apps/ompl ${PROJECT_SOURCE_DIR}/planner/test)
rope_add_test(planner_ompl_rope_simplifier_test SOURCES rope_simplifier_test.cc
  DEPS rope::planner_ompl Eigen3::Eigen TIMEOUT 300)
# The internal motion checks and nearest neighbours of rope::planner_ompl (src/).
rope_add_test(planner_ompl_motion_chain_test SOURCES motion_chain_test.cc
  DEPS rope::planner_ompl Eigen3::Eigen TIMEOUT 300)
rope_add_test(planner_ompl_flat_nearest_neighbors_test SOURCES flat_nearest_neighbors_test.cc
  DEPS rope::planner_ompl TIMEOUT 300)
foreach(t planner_ompl_rrt_rope_test planner_ompl_rope_simplifier_test
          planner_ompl_motion_chain_test)
  target_include_directories(${t} PRIVATE ${PROJECT_SOURCE_DIR}/apps/ompl)
endforeach()
foreach(t planner_ompl_motion_chain_test planner_ompl_flat_nearest_neighbors_test)
  target_include_directories(${t} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../src)
endforeach()

# The demo runs and finds a valid path. Each solve returns at its first exact solution (about 1 s
# in a Release build); the 60 s limit is for the sanitizer build, where the default 10 s ran out
# on a loaded machine ("no exact solution").
add_test(NAME rope_ompl_demo COMMAND rope_ompl_demo --quiet --time 60)
set_tests_properties(rope_ompl_demo PROPERTIES TIMEOUT 120)
