#include "mesh_repair_cgal.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/repair_polygon_soup.h>

#include <array>
#include <vector>

namespace rope::sim::detail {

SoupRepair repairAndOrientSoup(TriangleMesh& mesh) {
  using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
  using Point = Kernel::Point_3;
  namespace pmp = CGAL::Polygon_mesh_processing;

  SoupRepair r;
  r.triangles_before = mesh.triangles.size();
  r.vertices_before = mesh.vertices.size();
  std::vector<Point> points;
  points.reserve(mesh.vertices.size());
  for (const auto& v : mesh.vertices) points.emplace_back(v.x(), v.y(), v.z());
  std::vector<std::array<std::size_t, 3>> polygons;
  polygons.reserve(mesh.triangles.size());
  for (const auto& t : mesh.triangles) {
    polygons.push_back({static_cast<std::size_t>(t[0]), static_cast<std::size_t>(t[1]),
                        static_cast<std::size_t>(t[2])});
  }
  pmp::repair_polygon_soup(points, polygons);
  const std::vector<std::array<std::size_t, 3>> repaired = polygons;
  const std::vector<Point> repaired_points = points;
  r.manifold = pmp::orient_polygon_soup(points, polygons);
  // orient_polygon_soup reverses polygons in place (and renumbers singular points to copies):
  // polygon i is still polygon i, reversed when its second corner now sits where its third was.
  if (polygons.size() == repaired.size()) {
    for (std::size_t i = 0; i < polygons.size(); ++i) {
      const auto& was = repaired[i];
      const auto& now = polygons[i];
      int k = 0;
      while (k < 3 && points[now[k]] != repaired_points[was[0]]) ++k;
      if (k < 3 && points[now[(k + 1) % 3]] != repaired_points[was[1]]) ++r.reversed_triangles;
    }
  }

  mesh.vertices.clear();
  mesh.vertices.reserve(points.size());
  for (const auto& p : points) {
    mesh.vertices.emplace_back(static_cast<float>(p.x()), static_cast<float>(p.y()),
                               static_cast<float>(p.z()));
  }
  mesh.triangles.clear();
  mesh.triangles.reserve(polygons.size());
  for (const auto& p : polygons) {
    mesh.triangles.emplace_back(static_cast<int>(p[0]), static_cast<int>(p[1]),
                                static_cast<int>(p[2]));
  }
  r.triangles_after = mesh.triangles.size();
  r.vertices_after = mesh.vertices.size();
  return r;
}

}  // namespace rope::sim::detail
