# rope::planner: RRT-Rope and its baselines. Depends on Eigen and nanoflann only:
# no Bullet, OctoMap, PCL or GL header may be included here.
rope_add_library(planner
  SOURCES
    src/collision_checker.cc
  PUBLIC_DEPS Eigen3::Eigen
  PRIVATE_DEPS nanoflann::nanoflann)

if(ROPE_BUILD_TESTS)
  add_subdirectory(test)
endif()
