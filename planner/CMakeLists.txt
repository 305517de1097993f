# rope::planner: RRT-Rope and its baselines. Depends on Eigen and nanoflann only:
# no Bullet, OctoMap, PCL or GL header may be included here.
rope_add_library(planner
  SOURCES
    src/a_star.cc
    src/analytic_world.cc
    src/certify.cc
    src/collision_checker.cc
    src/nearest_neighbors.cc
    src/path_shorteners.cc
    src/plan_result.cc
    src/rope_shortener.cc
    src/shortener_blocked.cc
    src/shortener_corners.cc
    src/shortener_passes.cc
    src/shortener_taut.cc
    src/shortener_taut_contacts.cc
    src/escape_gate.cc
    src/shortener_wraps.cc
    src/rrt.cc
    src/rrt_connect.cc
    src/rrt_rope.cc
    src/rrt_rope_auto.cc
    src/rrt_star.cc
    src/termination.cc
    src/tree.cc
  PUBLIC_DEPS Eigen3::Eigen
  PRIVATE_DEPS nanoflann::nanoflann)

if(ROPE_BUILD_OMPL)
  add_subdirectory(ompl)
endif()

if(ROPE_BUILD_TESTS)
  add_subdirectory(test)
endif()
