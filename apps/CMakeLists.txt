# The rope_* binaries, grouped by what they compose (apps/README.md). Every one lands in
# <build>/bin; their names, flags and outputs are a contract (README.md).
#   common/      command-line helpers shared by the binaries, and the build's commit stamp
#   records/     experiment records, run stamps and OMPL benchmark logs (rope::records)
#   ompl/        rope::planner_ompl alone: RRT-Rope as an OMPL planner (demo, benchmark)
#   render/      rope::render alone
#   worlds/      rope::sim's meshes, generated worlds and scenarios
#   perception/  rope::sim's lidar, clouds and maps
#   planning/    the planners on rope::sim's planning map (+ OMPL peers, charts)
#   flight/      the closed loop: sim, planner and render together
if(ROPE_BUILD_OMPL)
  add_subdirectory(ompl)
endif()
if(ROPE_BUILD_RENDER)
  add_subdirectory(render)
endif()
if(ROPE_BUILD_SIM)
  add_subdirectory(common)
  add_subdirectory(records)
  add_subdirectory(worlds)
  add_subdirectory(perception)
  add_subdirectory(planning)
  add_subdirectory(flight)
endif()
