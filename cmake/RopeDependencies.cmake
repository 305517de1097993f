# Every third-party package rope uses, found once, exposed as imported targets.
# Headers of imported targets are treated as system headers, so -Werror applies to our code only.
find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nanoflann REQUIRED)

# planner peers
find_package(ompl 1.5 REQUIRED)
if(NOT TARGET rope_dep::ompl)
  add_library(rope_dep::ompl INTERFACE IMPORTED)
  target_include_directories(rope_dep::ompl SYSTEM INTERFACE ${OMPL_INCLUDE_DIRS})
  target_link_libraries(rope_dep::ompl INTERFACE ${OMPL_LIBRARIES})
endif()

# sim
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet)
if(NOT TARGET rope_dep::bullet)
  add_library(rope_dep::bullet ALIAS PkgConfig::BULLET)
endif()
find_package(octomap REQUIRED)
find_package(dynamicEDT3D REQUIRED)
if(NOT TARGET rope_dep::octomap)
  add_library(rope_dep::octomap INTERFACE IMPORTED)
  target_include_directories(rope_dep::octomap SYSTEM INTERFACE ${OCTOMAP_INCLUDE_DIRS}
    ${DYNAMICEDT3D_INCLUDE_DIRS})
  target_link_libraries(rope_dep::octomap INTERFACE ${DYNAMICEDT3D_LIBRARIES} ${OCTOMAP_LIBRARIES})
endif()
find_package(assimp REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(TBB REQUIRED)

# PCL 1.13 pulls VTK, whose targets need MPI::MPI_C: find MPI first.
find_package(MPI COMPONENTS C)
find_package(PCL 1.13 REQUIRED COMPONENTS common io filters)
if(NOT TARGET rope_dep::pcl)
  add_library(rope_dep::pcl INTERFACE IMPORTED)
  # Only the components we use: ${PCL_LIBRARIES} would also pull VTK's OpenGL and Qt, whose libGL
  # must not meet OSMesa in one process.
  target_include_directories(rope_dep::pcl SYSTEM INTERFACE ${PCL_INCLUDE_DIRS})
  target_link_libraries(rope_dep::pcl INTERFACE pcl_common pcl_io pcl_filters)
  target_compile_definitions(rope_dep::pcl INTERFACE ${PCL_DEFINITIONS})
endif()
# VTK ships with PCL; the world generator uses its marching cubes (vtkFlyingEdges3D).
find_package(VTK REQUIRED COMPONENTS CommonCore CommonDataModel FiltersCore FiltersGeneral
  IOPLY)

# render
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
if(NOT TARGET rope_dep::osmesa)
  add_library(rope_dep::osmesa ALIAS PkgConfig::OSMESA)
endif()
find_package(PNG REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
if(NOT TARGET rope_dep::cairo)
  add_library(rope_dep::cairo ALIAS PkgConfig::CAIRO)
endif()

if(ROPE_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()
