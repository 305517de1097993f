# rope::planner_ompl: RRT-Rope for OMPL users (RRTRope, ropeShortcutPath: rope/geometric/), the
# OMPL peers of RRT-Rope on the project's checker (ompl_peer.h) and the planner registry
# (planner_registry.h). Kept apart so that rope::planner needs only Eigen and nanoflann.
# OMPL is public: the rope/geometric headers include OMPL's.
rope_add_library(planner_ompl
  SOURCES
    src/motion_chain.cc
    src/ompl_peer.cc
    src/planner_registry.cc
    src/rope_simplifier.cc
    src/rrt_rope.cc
    src/space_checker.cc
    src/taut_path.cc
  PUBLIC_DEPS rope::planner rope_dep::ompl)
# RRTRope's escape test is the planner library's (planner/src/escape_gate.h, private there):
# one implementation for both planners.
target_include_directories(rope_planner_ompl PRIVATE ${PROJECT_SOURCE_DIR}/planner/src)

if(ROPE_BUILD_TESTS)
  add_subdirectory(test)
endif()
