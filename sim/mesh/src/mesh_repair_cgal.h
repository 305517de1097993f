#pragma once
// The repairs rope takes from CGAL's Polygon Mesh Processing (internal to rope::sim): the one
// translation unit that includes CGAL, so that its compile time is paid once.

#include "rope/sim/mesh/mesh.h"

#include <cstddef>

namespace rope::sim::detail {

struct SoupRepair {
  std::size_t triangles_before = 0;
  std::size_t triangles_after = 0;  // after removing degenerate and duplicate triangles
  std::size_t vertices_before = 0;
  std::size_t vertices_after = 0;      // after merging duplicates and splitting singular vertices
  std::size_t reversed_triangles = 0;  // triangles orient_polygon_soup turned round
  bool manifold = true;                // false when singular vertices had to be duplicated
};

// CGAL::Polygon_mesh_processing::repair_polygon_soup (merges duplicate points, removes
// degenerate and duplicate polygons), then orient_polygon_soup (Gueziec et al. 2001: a
// consistent orientation over each edge-connected piece, the first triangle of each piece
// keeping its winding; non-manifold vertices are duplicated). Geometry is unchanged: every
// vertex keeps its float coordinates.
SoupRepair repairAndOrientSoup(TriangleMesh& mesh);

}  // namespace rope::sim::detail
