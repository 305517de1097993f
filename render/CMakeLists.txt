# rope::render: OSMesa off-screen renders written as PNG, and the report figures.
# Draws plain geometry handed to it (and writes it as glTF); depends on no other rope module.
rope_add_library(render
  SOURCES
    src/errors.cc
    src/image.cc
    src/scene.cc
    src/camera.cc
    src/renderer.cc
    src/report.cc
    src/view_plan.cc
    src/gltf_scene.cc
  PUBLIC_DEPS Eigen3::Eigen
  PRIVATE_DEPS rope_dep::osmesa PNG::PNG rope_dep::cairo)

if(ROPE_BUILD_TESTS)
  add_subdirectory(test)
endif()
