// libFuzzer harness: rope::sim::loadMesh on arbitrary bytes written to a file whose extension
// (ROPE_FUZZ_MESH_EXT: ".ply", ".stl", ".obj") picks assimp's importer. One binary per format, so
// that each keeps a corpus of its own.
//
// Contract checked: loadMesh either returns a mesh with triangles, finite vertices and every
// index in range (what MeshWorld and the planner rely on) or throws rope::sim::InputError; any
// other exception, crash, leak or undefined behaviour (in rope or in assimp) is a finding.

#include "fuzz_input_file.h"
#include "rope/sim/core/errors.h"
#include "rope/sim/mesh/mesh.h"

#include <cstddef>
#include <cstdint>

#ifndef ROPE_FUZZ_MESH_EXT
#error "define ROPE_FUZZ_MESH_EXT, e.g. \".ply\""
#endif

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = rope::fuzz::writeInput("mesh" ROPE_FUZZ_MESH_EXT, data, size);
  try {
    const rope::sim::TriangleMesh mesh = rope::sim::loadMesh(path);
    ROPE_FUZZ_CHECK(!mesh.triangles.empty());
    for (const auto& v : mesh.vertices) ROPE_FUZZ_CHECK(v.allFinite());
    const auto n = static_cast<long long>(mesh.vertices.size());
    for (const auto& t : mesh.triangles) {
      for (int k = 0; k < 3; ++k) ROPE_FUZZ_CHECK(t[k] >= 0 && t[k] < n);
    }
    // What the loaders' callers compute first.
    (void)mesh.bounds();
    (void)rope::sim::analyseTopology(mesh);
  } catch (const rope::sim::InputError&) {
    // The documented outcome for a bad file.
  }
  return 0;
}
