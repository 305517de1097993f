# Header-only helpers of the binaries (flag parsing, mesh flags, statistics, JSON of a delta
# search) and the build's commit, for the benchmark outputs' stamps.
add_library(rope_apps_common INTERFACE)
target_include_directories(rope_apps_common INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})

# Regenerated at every build (the file changes only when the commit does).
set(ROPE_BUILD_INFO_CC ${PROJECT_BINARY_DIR}/generated/build_info.cc)
add_custom_target(rope_build_info_gen
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUT=${ROPE_BUILD_INFO_CC}
    -P ${PROJECT_SOURCE_DIR}/cmake/RopeGitDescribe.cmake
  BYPRODUCTS ${ROPE_BUILD_INFO_CC}
  COMMENT "git describe for the build stamp")
add_library(rope_build_info STATIC ${ROPE_BUILD_INFO_CC})
add_dependencies(rope_build_info rope_build_info_gen)
rope_target_defaults(rope_build_info)
target_include_directories(rope_build_info PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
