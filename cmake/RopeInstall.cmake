# The installed rope package: libraries, headers under include/rope/, and a CMake package
# (rope-config.cmake, rope-config-version.cmake, one rope-<component>-targets.cmake per
# component) so that a consumer writes
#   find_package(rope 0.1 REQUIRED COMPONENTS planner)   # or planner_ompl, sim, render
#   target_link_libraries(app PRIVATE rope::planner)
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(ROPE_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/rope)

# rope_install_component(<component> TARGETS <target>... HEADER_DIRS <dir>...)
# Installs the targets into the export set rope-<component>-targets (exported as rope::<name>
# for a target rope_<name>) and the headers of each dir (a module's include/ folder).
function(rope_install_component component)
  cmake_parse_arguments(ARG "" "" "TARGETS;HEADER_DIRS" ${ARGN})
  foreach(t IN LISTS ARG_TARGETS)
    string(REGEX REPLACE "^rope_" "" export_name ${t})
    set_target_properties(${t} PROPERTIES EXPORT_NAME ${export_name})
  endforeach()
  install(TARGETS ${ARG_TARGETS} EXPORT rope-${component}-targets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
    RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
    INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  foreach(d IN LISTS ARG_HEADER_DIRS)
    install(DIRECTORY ${d}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.h")
  endforeach()
  install(EXPORT rope-${component}-targets NAMESPACE rope:: DESTINATION ${ROPE_INSTALL_CMAKEDIR})
  set_property(GLOBAL APPEND PROPERTY ROPE_INSTALLED_COMPONENTS ${component})
endfunction()

# Called once at the end of the top-level CMakeLists.txt, when every target exists.
function(rope_install_package)
  rope_install_component(planner TARGETS rope_planner
    HEADER_DIRS ${PROJECT_SOURCE_DIR}/planner/include)
  if(ROPE_BUILD_OMPL)
    rope_install_component(planner_ompl TARGETS rope_planner_ompl
      HEADER_DIRS ${PROJECT_SOURCE_DIR}/planner/ompl/include)
  endif()
  if(ROPE_BUILD_RENDER)
    rope_install_component(render TARGETS rope_render
      HEADER_DIRS ${PROJECT_SOURCE_DIR}/render/include)
  endif()
  if(ROPE_BUILD_SIM)
    rope_install_component(sim TARGETS rope_sim rope_sim_worldgen rope_sim_cloud
      HEADER_DIRS ${ROPE_SIM_INCLUDE_DIRS})
  endif()

  get_property(ROPE_INSTALLED_COMPONENTS GLOBAL PROPERTY ROPE_INSTALLED_COMPONENTS)
  configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/rope-config.cmake.in
    ${PROJECT_BINARY_DIR}/cmake/rope-config.cmake
    INSTALL_DESTINATION ${ROPE_INSTALL_CMAKEDIR})
  # 0.x: a minor version may break the API.
  write_basic_package_version_file(${PROJECT_BINARY_DIR}/cmake/rope-config-version.cmake
    VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
  install(FILES
    ${PROJECT_BINARY_DIR}/cmake/rope-config.cmake
    ${PROJECT_BINARY_DIR}/cmake/rope-config-version.cmake
    ${PROJECT_SOURCE_DIR}/cmake/RopeFindDependencies.cmake
    DESTINATION ${ROPE_INSTALL_CMAKEDIR})
endfunction()
