#pragma once
/// @file
/// What a mesh is made of, before rope flies in it: size, bounds, connected components, holes,
/// non-manifold edges, orientation and the up axis, and the scenario options (`mesh_options:`,
/// `region:`, see scenario.h) that would fix what is wrong. `rope_mesh inspect` prints it.

#include "rope/sim/mesh.h"
#include "rope/sim/mesh_options.h"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace rope::sim {

/// Merges vertices with identical coordinates (the first occurrence keeps its place; triangles
/// are renumbered, none removed). STL files store each triangle's corners apart, and assimp's
/// vertex joining keeps corners whose face normals differ apart, so a mine exported as STL comes
/// out as a soup of separate triangles until its vertices are welded.
/// @return the number of vertices merged away.
std::size_t weldVertices(TriangleMesh& mesh);

/// Edge-connected components: triangles that share an edge (two vertex indices, in either
/// direction, non-manifold edges included) are in the same component. Component 0 is the one
/// with the most triangles, ties broken by the lowest first triangle, so the numbering is
/// deterministic.
/// @return the component of every triangle; `count` receives the number of components.
[[nodiscard]] std::vector<int> triangleComponents(const TriangleMesh& mesh, int& count);

/// Signed volume (m^3) of the cones from `reference` to every triangle, positive for triangles
/// facing the free space in rope's convention (the enclosedVolume_m3 sign). Independent of the
/// reference for a closed mesh; for an open mesh the difference between two references is the
/// flux through the holes.
[[nodiscard]] double signedVolume_m3(const TriangleMesh& mesh, const Eigen::Vector3d& reference);

/// Which way a mesh faces, as far as its signed volume tells.
enum class MeshOrientation {
  kFacesFreeSpace,  ///< rope's convention: the cavity's triangles face the cavity
  kFacesRock,       ///< inside-out (a common export): fix with mesh_options.flip_winding
  kUndetermined,    ///< open or mixed so that the sign depends on where it is measured
};
[[nodiscard]] const char* toString(MeshOrientation orientation);

/// One edge-connected component.
struct MeshComponent {
  std::size_t triangles = 0;
  Eigen::AlignedBox3d bounds;
  double area_m2 = 0.0;
  double signed_volume_m3 = 0.0;  ///< about the component's bounds centre
  std::size_t boundary_edges = 0;
  bool closed = false;            ///< no boundary, non-manifold or inconsistently wound edge
};

/// The inspection of a mesh.
struct MeshInspection {
  std::string file;  ///< as given, empty for a mesh in memory
  std::size_t triangles = 0;
  std::size_t vertices = 0;         ///< as loaded
  std::size_t welded_vertices = 0;  ///< after weldVertices (topology is counted on these)
  Eigen::AlignedBox3d bounds;
  Eigen::Vector3d extents_m = Eigen::Vector3d::Zero();
  double area_m2 = 0.0;
  MeshTopology topology;
  bool closed = false;  ///< MeshTopology::closed()
  std::vector<MeshComponent> components;  ///< largest first (triangleComponents' order)
  /// Signed volume about the bounds centre, and about the bounds' lowest corner: equal for a
  /// closed mesh; their relative difference measures how open the mesh is.
  double signed_volume_m3 = 0.0;
  double signed_volume_corner_m3 = 0.0;
  MeshOrientation orientation = MeshOrientation::kUndetermined;
  /// The thinnest extent's axis ('x', 'y' or 'z'): vertical for a flat mine. Set only when the
  /// mesh is flat, i.e. the thinnest extent is below half the next one.
  std::optional<char> thinnest_axis;
  bool up_axis_disagrees = false;  ///< the mesh is flat and its thinnest axis is not z
  /// Stray components: fewer than 1% of the largest component's triangles, or a bounding-box
  /// diagonal under a tenth of its.
  std::size_t stray_components = 0;
  std::size_t stray_triangles = 0;
  std::size_t largest_stray_triangles = 0;
  /// What is wrong, one sentence each, with the option that fixes it.
  std::vector<std::string> findings;
  /// The scenario options that fix the findings (as they go into the YAML file).
  MeshOptions suggested;
  bool suggest_region = false;           ///< open mesh: close it with a region
  Eigen::AlignedBox3d suggested_region;  ///< the bounds, rounded outwards to 0.1 m
};

/// Inspects a mesh (all O(triangles log triangles)).
/// @param file the file the mesh came from, for the messages and the COLLADA up-axis hint
///        (loadMesh turns a COLLADA scene's Y up into Z up, so a flat COLLADA mine that comes
///        out thin along y was tagged Y_UP while its data is Z up: `up_axis: -y` undoes the turn).
[[nodiscard]] MeshInspection inspectMesh(const TriangleMesh& mesh, const std::string& file = {});

/// The suggested options as a YAML fragment (`mesh_options:` and `region:` blocks), empty when
/// nothing needs fixing.
[[nodiscard]] std::string suggestedYaml(const MeshInspection& inspection);

}  // namespace rope::sim
