# The third-party packages of each rope component, found and exposed as rope_dep::* imported
# targets. Used twice: by the build (RopeDependencies.cmake: find_package REQUIRED) and by the
# installed package (rope-config.cmake sets ROPE_FINDING_FOR_PACKAGE, so that a missing package
# makes find_package(rope) fail through find_dependency instead of stopping the consumer's
# configure). Everything here is a macro: find_dependency's return() must leave the config file.
# Headers of imported targets are system headers, so -Werror applies to rope's code only.

macro(_rope_find)
  if(ROPE_FINDING_FOR_PACKAGE)
    find_dependency(${ARGV})
  else()
    find_package(${ARGV} REQUIRED)
  endif()
endmacro()

# pkg-config module <module> as the imported target rope_dep::<name>.
macro(_rope_find_pkgconfig name prefix module)
  _rope_find(PkgConfig)
  if(ROPE_FINDING_FOR_PACKAGE)
    pkg_check_modules(${prefix} QUIET IMPORTED_TARGET ${module})
    if(NOT ${prefix}_FOUND)
      set(${CMAKE_FIND_PACKAGE_NAME}_NOT_FOUND_MESSAGE
        "rope needs the pkg-config module '${module}', which was not found")
      set(${CMAKE_FIND_PACKAGE_NAME}_FOUND FALSE)
      return()
    endif()
  else()
    pkg_check_modules(${prefix} REQUIRED IMPORTED_TARGET ${module})
  endif()
  if(NOT TARGET rope_dep::${name})
    add_library(rope_dep::${name} INTERFACE IMPORTED)
    target_link_libraries(rope_dep::${name} INTERFACE PkgConfig::${prefix})
  endif()
endmacro()

# rope::planner: Eigen and nanoflann, nothing else.
macro(rope_find_planner_dependencies)
  _rope_find(Eigen3 3.4 NO_MODULE)
  _rope_find(nanoflann)
endmacro()

# rope::planner_ompl: OMPL (1.5 from Debian; 1.6 and later export ompl::ompl).
macro(rope_find_planner_ompl_dependencies)
  rope_find_planner_dependencies()
  _rope_find(ompl 1.5)
  if(NOT TARGET rope_dep::ompl)
    add_library(rope_dep::ompl INTERFACE IMPORTED)
    if(TARGET ompl::ompl)
      target_link_libraries(rope_dep::ompl INTERFACE ompl::ompl)
    else()
      target_include_directories(rope_dep::ompl SYSTEM INTERFACE ${OMPL_INCLUDE_DIRS})
      target_link_libraries(rope_dep::ompl INTERFACE ${OMPL_LIBRARIES})
    endif()
  endif()
endmacro()

# rope::sim, rope::sim_worldgen, rope::sim_cloud.
macro(rope_find_sim_dependencies)
  rope_find_planner_dependencies()
  _rope_find(Threads)
  _rope_find_pkgconfig(bullet BULLET bullet)
  _rope_find(octomap)
  if(NOT TARGET rope_dep::octomap)
    add_library(rope_dep::octomap INTERFACE IMPORTED)
    target_include_directories(rope_dep::octomap SYSTEM INTERFACE ${OCTOMAP_INCLUDE_DIRS})
    target_link_libraries(rope_dep::octomap INTERFACE ${OCTOMAP_LIBRARIES})
  endif()
  _rope_find(assimp)
  _rope_find(yaml-cpp)
  _rope_find(TBB)
  # PCL 1.13 pulls VTK, whose targets need MPI::MPI_C (and so the C language): find MPI first.
  find_package(MPI QUIET COMPONENTS C)
  _rope_find(PCL 1.13 COMPONENTS common io filters)
  if(NOT TARGET rope_dep::pcl)
    add_library(rope_dep::pcl INTERFACE IMPORTED)
    # Only the components we use: ${PCL_LIBRARIES} would also pull VTK's OpenGL and Qt, whose
    # libGL must not meet OSMesa in one process.
    target_include_directories(rope_dep::pcl SYSTEM INTERFACE ${PCL_INCLUDE_DIRS})
    target_link_libraries(rope_dep::pcl INTERFACE pcl_common pcl_io pcl_filters)
    target_compile_definitions(rope_dep::pcl INTERFACE ${PCL_DEFINITIONS})
  endif()
  # The world generator's marching cubes (vtkFlyingEdges3D) and the SMP backend switch.
  _rope_find(VTK COMPONENTS CommonCore CommonDataModel FiltersCore)
endmacro()

# rope::render.
macro(rope_find_render_dependencies)
  _rope_find(Eigen3 3.4 NO_MODULE)
  _rope_find_pkgconfig(osmesa OSMESA osmesa)
  _rope_find_pkgconfig(cairo CAIRO cairo)
  _rope_find(PNG)
endmacro()
