# Every third-party package the enabled parts of rope use, found once (RopeFindDependencies.cmake
# has the per-component lists, shared with the installed package).
include(RopeFindDependencies)

rope_find_planner_dependencies()
if(ROPE_BUILD_OMPL)
  rope_find_planner_ompl_dependencies()
endif()
if(ROPE_BUILD_SIM)
  rope_find_sim_dependencies()
endif()
if(ROPE_BUILD_RENDER)
  rope_find_render_dependencies()
endif()
# rope::charts: PLplot's C library (its pngcairo device is a run-time plug-in,
# plplot-driver-cairo; rope::charts checks for it when it draws).
if(ROPE_BUILD_CHARTS)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(PLPLOT REQUIRED IMPORTED_TARGET plplot)
  find_package(PNG REQUIRED)
endif()
# The binaries' command lines and JSON outputs.
if(ROPE_BUILD_SIM OR ROPE_BUILD_RENDER)
  find_package(CLI11 REQUIRED)
  find_package(nlohmann_json 3 REQUIRED)
endif()
