// The mesh import proper: assimp reads the file and rope walks the scene it returns.
#pragma once

#include "rope/sim/mesh/mesh.h"

#include <string>
#include <vector>

namespace rope::sim::detail {

// assimp's import and rope's walk of the scene it returns: every index checked, the frame made
// metres and Z up. Throws InputError for a file it cannot read; `warnings` gets what it forgave.
TriangleMesh importWithAssimp(const std::string& path, std::vector<std::string>& warnings);

}  // namespace rope::sim::detail
