# rope::sim: the stope in Bullet, the lidar, clouds, OctoMaps, and the adapters that give the
# planner its collision checker. Depends on rope::planner (never the other way round).
#
# One folder per part (docs/architecture.md), each with include/rope/sim/<part>/, src/ and test/:
#   core        errors, limits, atomic files, the isolated call, exit codes and the progress line
#   mesh        loading, mesh options, inspection, repair, winding number, BVH, free-space grid
#   scenario    scenario files, check, propose, the world generator, the defect zoo, delta model
#   perception  sweeps, the lidar, clouds
#   map         the mapper, octree files, the planning map
#   flight      the path follower, the explorer, the closed-loop flight
# The parts build into rope_sim (plus rope_sim_worldgen, which alone links VTK, and rope_sim_cloud,
# which alone links PCL); a part includes only the parts listed before it.
set(ROPE_SIM_PARTS core mesh scenario perception map flight)

set(ROPE_SIM_SOURCES
  core/src/errors.cc
  core/src/cli.cc
  core/src/atomic_file.cc
  core/src/limits.cc
  core/src/isolated_call.cc

  mesh/src/mesh.cc
  mesh/src/assimp_import.cc
  mesh/src/assimp_scene_fixes.cc
  mesh/src/mesh_world.cc
  mesh/src/free_space_grid.cc
  mesh/src/free_space_grid_queries.cc
  mesh/src/winding_number.cc
  mesh/src/mesh_inspection.cc
  mesh/src/mesh_file_tag.cc
  mesh/src/up_axis_hint.cc
  mesh/src/passage_width.cc
  mesh/src/mesh_options.cc
  mesh/src/mesh_repair_cgal.cc
  mesh/src/triangle_bvh.cc
  mesh/src/clearance_grid.cc
  mesh/src/grid_path.cc

  scenario/src/mesh_defects.cc
  scenario/src/defect_tools.cc
  scenario/src/defect_cuts.cc
  scenario/src/defect_additions.cc
  scenario/src/defect_writers.cc
  scenario/src/scenario.cc
  scenario/src/delta_model.cc
  scenario/src/scenario_check.cc
  scenario/src/scenario_proposal.cc

  perception/src/lidar.cc

  map/src/mapper.cc
  map/src/ordered_pass.cc
  map/src/planning_map.cc
  map/src/planning_map_distance.cc
  map/src/planning_map_queries.cc
  map/src/octree_file.cc

  flight/src/explorer.cc
  flight/src/path_follower.cc
  flight/src/flight.cc
  flight/src/flight_phases.cc
  flight/src/flight_options.cc
  flight/src/flight_paths.cc
)
# mesh_world.h exposes Bullet types (collisionWorld(), shape()); mapper.h exposes octomap::OcTree.
set(ROPE_SIM_PUBLIC_DEPS rope::planner Eigen3::Eigen rope_dep::bullet rope_dep::octomap)
# The lidar and the mapper run in parallel with TBB.
set(ROPE_SIM_PRIVATE_DEPS Threads::Threads assimp::assimp yaml-cpp TBB::tbb)
# CGAL's polygon mesh processing (header-only, Debian libcgal-dev) orients and repairs mesh soups
# in mesh/src/mesh_repair_cgal.cc, the one file that includes it.
find_package(CGAL 5.5 REQUIRED)
list(APPEND ROPE_SIM_PRIVATE_DEPS CGAL::CGAL)

rope_add_library(sim
  SOURCES ${ROPE_SIM_SOURCES}
  PUBLIC_DEPS ${ROPE_SIM_PUBLIC_DEPS}
  PRIVATE_DEPS ${ROPE_SIM_PRIVATE_DEPS})

# Each part's public headers; its src/ holds the headers private to rope::sim.
set(ROPE_SIM_INCLUDE_DIRS "")
foreach(part IN LISTS ROPE_SIM_PARTS)
  list(APPEND ROPE_SIM_INCLUDE_DIRS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/include)
  target_include_directories(rope_sim PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/${part}/include>
    PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/${part}/src)
endforeach()
set(ROPE_SIM_INCLUDE_DIRS ${ROPE_SIM_INCLUDE_DIRS} PARENT_SCOPE)

# The world generator is a library of its own so that only it links VTK (privately).
rope_add_library(sim_worldgen
  SOURCES scenario/src/world_generator.cc scenario/src/vtk_smp_sequential.cc
  PUBLIC_DEPS rope_sim
  PRIVATE_DEPS VTK::CommonCore VTK::CommonDataModel VTK::FiltersCore)
target_include_directories(rope_sim_worldgen PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/scenario/src
  ${CMAKE_CURRENT_SOURCE_DIR}/core/src ${CMAKE_CURRENT_SOURCE_DIR}/mesh/src)
# VTK 9.1's vtkSMPTools.h is not valid C++20: this one file is compiled as C++17.
set_source_files_properties(scenario/src/vtk_smp_sequential.cc PROPERTIES COMPILE_OPTIONS -std=c++17)

# PCL stays in a library of its own (it compiles slowly and pulls VTK): only what writes clouds
# links it.
rope_add_library(sim_cloud SOURCES perception/src/cloud.cc PUBLIC_DEPS rope_sim rope_dep::pcl)

if(ROPE_BUILD_TESTS)
  # Scenes, meshes and flights the parts' tests share.
  add_library(rope_sim_testing INTERFACE)
  target_include_directories(rope_sim_testing INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/testing/include)
  foreach(part IN LISTS ROPE_SIM_PARTS)
    add_subdirectory(${part}/test)
  endforeach()
endif()
