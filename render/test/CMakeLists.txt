# rope::render unit tests: one file per header (the renderer has a second one for its goldens).
# Goldens live in golden/; ROPE_UPDATE_GOLDEN=1 in the environment rewrites them.
foreach(t errors image scene camera renderer renderer_golden report view_plan)
  rope_add_test(render_${t}_test SOURCES ${t}_test.cc DEPS rope::render TIMEOUT 120)
endforeach()
# The glTF writer, its GLB read back with nlohmann::json.
rope_add_test(render_gltf_scene_test SOURCES gltf_scene_test.cc
  DEPS rope::render nlohmann_json::nlohmann_json TIMEOUT 120)

# The renderer next to the system libGL, linked first (the VTK hazard).
find_package(OpenGL QUIET)
if(TARGET OpenGL::GL)
  rope_add_test(render_renderer_libgl_test SOURCES renderer_libgl_test.cc
    DEPS OpenGL::GL rope::render TIMEOUT 120)
endif()
