# libFuzzer harnesses (ROPE_FUZZ=ON, clang only; see cmake/RopeSanitizers.cmake and
# scripts/fuzz.sh). Each harness links rope::sim (and through it rope::planner): no PCL, VTK or
# renderer. `cmake --build <dir> --target rope_fuzzers` builds them all.
# Seed corpora in corpus/<fuzzer>/, dictionaries in dict/, known crashers in regressions/<fuzzer>/.

# rope_add_fuzzer(<name> SOURCES ... [DEFINITIONS ...])
function(rope_add_fuzzer name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEFINITIONS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  rope_target_defaults(${name})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE ${ARG_DEFINITIONS})
  target_link_libraries(${name} PRIVATE rope::sim)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/fuzz)
  add_dependencies(rope_fuzzers ${name})
endfunction()

add_custom_target(rope_fuzzers)
rope_add_fuzzer(fuzz_scenario SOURCES fuzz_scenario.cc)
rope_add_fuzzer(fuzz_mesh_ply SOURCES fuzz_mesh.cc DEFINITIONS ROPE_FUZZ_MESH_EXT=".ply")
rope_add_fuzzer(fuzz_mesh_stl SOURCES fuzz_mesh.cc DEFINITIONS ROPE_FUZZ_MESH_EXT=".stl")
rope_add_fuzzer(fuzz_mesh_obj SOURCES fuzz_mesh.cc DEFINITIONS ROPE_FUZZ_MESH_EXT=".obj")
rope_add_fuzzer(fuzz_octomap SOURCES fuzz_octomap.cc)
rope_add_fuzzer(fuzz_cli SOURCES fuzz_cli.cc)
rope_add_fuzzer(fuzz_runs_csv SOURCES fuzz_runs_csv.cc)
target_link_libraries(fuzz_runs_csv PRIVATE rope::records)
rope_add_fuzzer(fuzz_delta_model SOURCES fuzz_delta_model.cc)

# Writes the .bt seeds of corpus/fuzz_octomap/ with OctoMap itself (run by hand, see README.md).
add_executable(rope_fuzz_make_bt_seeds make_bt_seeds.cc)
rope_target_defaults(rope_fuzz_make_bt_seeds)
target_link_libraries(rope_fuzz_make_bt_seeds PRIVATE rope_dep::octomap)
set_target_properties(rope_fuzz_make_bt_seeds PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/fuzz)
