# Per-target defaults: C++20, warnings on, warnings as errors when ROPE_WERROR is set.
# No global flags: every rope target calls rope_target_defaults(), which also adds the sanitizer
# flags of a ROPE_SANITIZE or ROPE_FUZZ build.
function(rope_target_defaults target)
  target_compile_features(${target} PUBLIC cxx_std_20)
  set_target_properties(${target} PROPERTIES CXX_EXTENSIONS OFF)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic
    $<$<BOOL:${ROPE_WERROR}>:-Werror>)
  rope_target_sanitize(${target})  # cmake/RopeSanitizers.cmake; nothing unless ROPE_SANITIZE
endfunction()

# rope_add_library(<name> SOURCES ... PUBLIC_DEPS ... PRIVATE_DEPS ...)
# Creates rope_<name> with alias rope::<name>, public headers in <module>/include.
function(rope_add_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(rope_${name} ${ARG_SOURCES})
  add_library(rope::${name} ALIAS rope_${name})
  rope_target_defaults(rope_${name})
  target_include_directories(rope_${name} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:include>)
  target_link_libraries(rope_${name} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
endfunction()

# rope_add_executable(<name> SOURCES ... DEPS ...): an executable in <build>/bin.
function(rope_add_executable name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  rope_target_defaults(${name})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS})
endfunction()
