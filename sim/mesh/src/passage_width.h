#pragma once
// The typical width of a mesh's passages, in the mesh's own units (internal to rope::sim): what
// tells a mine modelled in centimetres or millimetres from one in metres when the file does not
// say (rope_mesh inspect's unit hint).

#include "rope/sim/mesh/mesh.h"

#include <optional>

namespace rope::sim::detail {

/// The median, over up to 2,000 triangles spread evenly through the mesh, of the distance from
/// each triangle's centroid along its normal to the next triangle, the farther of the two ways
/// (one way usually leaves the mine, the other crosses the passage; on a rough scan the nearer
/// meets the next bump): the distance across the passage. Nothing when no ray meets a triangle.
[[nodiscard]] std::optional<double> typicalPassageWidth(const TriangleMesh& mesh);

}  // namespace rope::sim::detail
