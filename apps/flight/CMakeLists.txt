# The closed loop: a mission flown in rope::sim with a rope::planner planner, reported with
# rope::render. rope_fly and its output writer (shared with tests/), and the flight benchmark.
add_library(rope_fly_outputs STATIC fly_outputs.cc flight_metrics.cc flight_scene.cc fly_format.cc
  mesh_credit.cc viewer_page.cc viewer_assets.cc fault_flags.cc)
rope_target_defaults(rope_fly_outputs)
target_include_directories(rope_fly_outputs PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rope_fly_outputs
  PUBLIC rope::sim rope::sim_cloud rope::render rope_apps_common nlohmann_json::nlohmann_json
    CLI11::CLI11
  PRIVATE rope_dep::octomap)
# meshes/README.md compiled in: its credits table is how the renders credit a public mesh.
set(rope_meshes_readme ${PROJECT_SOURCE_DIR}/meshes/README.md)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${rope_meshes_readme})
file(READ ${rope_meshes_readme} ROPE_MESHES_README)
configure_file(meshes_readme.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/meshes_readme.h @ONLY)
target_include_directories(rope_fly_outputs PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
# viewer.html: the page template and three.js r111 (Debian's libjs-three, MIT) go into the library
# by the assembler's .incbin (viewer_assets.cc). Without libjs-three rope_fly writes no viewer.
set(rope_three_dir /usr/share/javascript/three)
set(rope_viewer_files ${CMAKE_CURRENT_SOURCE_DIR}/viewer.html)
if(EXISTS ${rope_three_dir}/three.min.js AND EXISTS ${rope_three_dir}/examples/js/loaders/GLTFLoader.js
    AND EXISTS ${rope_three_dir}/examples/js/controls/OrbitControls.js)
  list(APPEND rope_viewer_files ${rope_three_dir}/three.min.js
    ${rope_three_dir}/examples/js/loaders/GLTFLoader.js
    ${rope_three_dir}/examples/js/controls/OrbitControls.js)
  target_compile_definitions(rope_fly_outputs PRIVATE ROPE_HAVE_THREE_JS=1
    ROPE_THREE_JS="${rope_three_dir}/three.min.js"
    ROPE_THREE_GLTF_LOADER="${rope_three_dir}/examples/js/loaders/GLTFLoader.js"
    ROPE_THREE_ORBIT_CONTROLS="${rope_three_dir}/examples/js/controls/OrbitControls.js")
else()
  message(WARNING "libjs-three not found in ${rope_three_dir}: rope_fly will write no viewer.html")
  target_compile_definitions(rope_fly_outputs PRIVATE ROPE_HAVE_THREE_JS=0)
endif()
target_compile_definitions(rope_fly_outputs PRIVATE
  ROPE_VIEWER_TEMPLATE="${CMAKE_CURRENT_SOURCE_DIR}/viewer.html")
set_source_files_properties(viewer_assets.cc PROPERTIES OBJECT_DEPENDS "${rope_viewer_files}")
rope_add_executable(rope_fly SOURCES rope_fly.cc
  DEPS rope_fly_outputs rope::planner_ompl rope_apps_common CLI11::CLI11)
if(ROPE_BUILD_BENCHMARKS)
  rope_add_executable(rope_bench_fly SOURCES rope_bench_fly.cc bench_fly_flags.cc bench_fly_run.cc
    bench_fly_report.cc
    DEPS rope_fly_outputs rope::planner_ompl rope_apps_common CLI11::CLI11
      nlohmann_json::nlohmann_json)
  target_compile_definitions(rope_bench_fly PRIVATE ROPE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    ROPE_BINARY_DIR="${PROJECT_BINARY_DIR}")
endif()
