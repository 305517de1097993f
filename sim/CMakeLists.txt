# rope::sim: the stope in Bullet, the lidar, clouds, OctoMaps, and the adapters that give the
# planner its collision checker. Depends on rope::planner (never the other way round).
#
# Sections: each adds its sources to the lists below. Keep the lists explicit.

set(ROPE_SIM_SOURCES
  src/errors.cc
  src/cli.cc
  src/atomic_file.cc
  src/limits.cc
  src/run_stamp.cc
  src/ompl_benchmark_log.cc
)
set(ROPE_SIM_PUBLIC_DEPS rope::planner Eigen3::Eigen)
set(ROPE_SIM_PRIVATE_DEPS Threads::Threads)

# --- worlds: scenario files, loader, world generator ----------------------------------------
list(APPEND ROPE_SIM_SOURCES
  src/isolated_call.cc
  src/mesh.cc
  src/mesh_world.cc
  src/free_space_grid.cc
  src/winding_number.cc
  src/mesh_inspection.cc
  src/passage_width.cc
  src/mesh_options.cc
  src/mesh_repair_cgal.cc
  src/mesh_defects.cc
  src/triangle_bvh.cc
  src/clearance_grid.cc
  src/grid_path.cc
  src/scenario.cc
  src/delta_model.cc
  src/scenario_check.cc
  src/scenario_proposal.cc
)
# mesh_world.h exposes Bullet types (collisionWorld(), shape()).
list(APPEND ROPE_SIM_PUBLIC_DEPS rope_dep::bullet)
list(APPEND ROPE_SIM_PRIVATE_DEPS assimp::assimp yaml-cpp)
# CGAL's polygon mesh processing (header-only, Debian libcgal-dev) orients and repairs mesh soups
# in src/mesh_repair_cgal.cc, the one file that includes it.
find_package(CGAL 5.5 REQUIRED)
list(APPEND ROPE_SIM_PRIVATE_DEPS CGAL::CGAL)
# The world generator is a library of its own so that only it links VTK (privately).
rope_add_library(sim_worldgen
  SOURCES src/world_generator.cc src/vtk_smp_sequential.cc
  PUBLIC_DEPS rope_sim
  PRIVATE_DEPS VTK::CommonCore VTK::CommonDataModel VTK::FiltersCore)
# VTK 9.1's vtkSMPTools.h is not valid C++20: this one file is compiled as C++17.
set_source_files_properties(src/vtk_smp_sequential.cc PROPERTIES COMPILE_OPTIONS -std=c++17)

# --- perception: mesh world, lidar, clouds, mapping, planning map ----------------------------
list(APPEND ROPE_SIM_SOURCES
  src/lidar.cc
  src/mapper.cc
  src/planning_map.cc
  src/experiment.cc
  src/octree_file.cc
  src/explorer.cc
)
# mapper.h exposes octomap::OcTree; the lidar casts through Bullet; TBB runs rays in parallel.
list(APPEND ROPE_SIM_PUBLIC_DEPS rope_dep::octomap)
list(APPEND ROPE_SIM_PRIVATE_DEPS rope_dep::bullet TBB::tbb)
# PCL stays in a library of its own (it compiles slowly and pulls VTK): only what writes clouds
# links it.
rope_add_library(sim_cloud SOURCES src/cloud.cc PUBLIC_DEPS rope_sim rope_dep::pcl)

# --- flight: point-UAV model and closed-loop scenario (lead) ----------------------------------
list(APPEND ROPE_SIM_SOURCES
  src/path_follower.cc
  src/flight.cc
)

# ---------------------------------------------------------------------------------------------
rope_add_library(sim
  SOURCES ${ROPE_SIM_SOURCES}
  PUBLIC_DEPS ${ROPE_SIM_PUBLIC_DEPS}
  PRIVATE_DEPS ${ROPE_SIM_PRIVATE_DEPS})

if(ROPE_BUILD_TESTS)
  add_subdirectory(test)
endif()
