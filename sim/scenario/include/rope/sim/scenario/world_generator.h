#pragma once
/// @file
/// Procedural stope worlds: each is the zero level set of a free-space signed distance field
/// (positive in the cavity, negative in rock) roughened by seeded hash noise, meshed by marching
/// cubes (VTK's flying edges, sequential) into a closed mesh whose triangles face the cavity.
///
/// The worlds are modelled on the three test environments of Petit & Lussier Desbiens, "RRT-Rope"
/// (IEEE SMC 2021), Sec. V and Fig. 5: a drift into an inclined flat stope (env1), a classic
/// cylindrical stope with drifts at the top (env2), an indoor hall of rooms, doors and columns
/// (env3), plus env2-like stopes of growing depth for scaling studies.

#include "rope/sim/mesh/mesh.h"

#include <cstdint>
#include <string>
#include <vector>

namespace rope::sim {

/// A world the generator knows.
struct WorldInfo {
  std::string name;             ///< e.g. "env2", "stope-depth-60"
  std::string description;      ///< one line
  double default_resolution_m;  ///< marching-cubes grid step used for the committed mesh
};

/// Every world, in a fixed order: env1, env2, env3, stope-depth-30, -60, -120, -200.
[[nodiscard]] const std::vector<WorldInfo>& worldCatalogue();

/// Generates a world. The result depends only on (name, seed, resolution_m), never on the thread
/// count or the machine's locale: the noise is our own integer hash, the mesher runs sequentially.
/// @param resolution_m grid step, metres; 0 picks the world's default.
/// @pre resolution_m is 0 or in [0.05, 2].
/// @throws InputError for an unknown name (field "env") or a bad resolution (field "resolution").
[[nodiscard]] TriangleMesh generateWorld(const std::string& name, std::uint64_t seed,
                                         double resolution_m = 0.0);

}  // namespace rope::sim
