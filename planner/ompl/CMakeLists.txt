# rope::planner_ompl: the OMPL peers of RRT-Rope on the project's checker, and the planner
# registry used by the binaries. Kept apart so that rope::planner needs only Eigen and nanoflann.
rope_add_library(planner_ompl
  SOURCES
    src/ompl_peer.cc
  PUBLIC_DEPS rope::planner
  PRIVATE_DEPS rope_dep::ompl)
