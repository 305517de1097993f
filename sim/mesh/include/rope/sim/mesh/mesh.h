#pragma once
/// @file
/// Triangle meshes of the stope worlds: loading (any format assimp reads) and binary PLY output.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstddef>
#include <string>
#include <vector>

namespace rope::sim {

/// An indexed triangle mesh in the world frame: metres, Z up.
struct TriangleMesh {
  std::vector<Eigen::Vector3f> vertices;  ///< metres, world frame, Z up
  std::vector<Eigen::Vector3i>
      triangles;  ///< vertex indices, wound counter-clockwise seen from the
                  ///< free space, so (b-a)x(c-a) faces the free space

  /// Axis-aligned bounds of the vertices (empty box when there are none).
  [[nodiscard]] Eigen::AlignedBox3d bounds() const;
};

/// Edge statistics of a triangle mesh: a closed, consistently wound surface has every (undirected)
/// edge in exactly two triangles, once in each direction.
struct MeshTopology {
  std::size_t edges = 0;                 ///< distinct undirected edges
  std::size_t boundary_edges = 0;        ///< edges in one triangle only (holes)
  std::size_t nonmanifold_edges = 0;     ///< edges in three or more triangles
  std::size_t inconsistent_edges = 0;    ///< edges in two triangles that run the same direction
  std::size_t degenerate_triangles = 0;  ///< triangles with a repeated vertex index

  /// Closed and consistently wound.
  [[nodiscard]] bool closed() const {
    return edges > 0 && boundary_edges == 0 && nonmanifold_edges == 0 && inconsistent_edges == 0 &&
           degenerate_triangles == 0;
  }
};

/// Counts the edges of the mesh by how many triangles use them and in which direction.
[[nodiscard]] MeshTopology analyseTopology(const TriangleMesh& mesh);

/// Volume enclosed by a closed mesh, m^3 (divergence theorem), signed so that it is positive when
/// the triangles face inwards, i.e. towards an enclosed free space as TriangleMesh requires.
[[nodiscard]] double enclosedVolume_m3(const TriangleMesh& mesh);

/// Loads any mesh assimp reads (PLY, OBJ, STL, DAE, ...), merging all meshes with their node
/// transforms (a mesh that several nodes instance appears once per node) and joining identical
/// vertices. The file's unit scale and up axis are honoured: COLLADA `<unit meter=..>` and
/// `<up_axis>` (assimp applies the unit and turns every COLLADA scene Y up; we turn it back to Z
/// up), and assimp's `UnitScaleFactor` / `UpAxis` / `UpAxisSign` metadata where a format sets them
/// (FBX). Formats without such information are taken as metres, Z up. Points and lines are
/// dropped; quads and polygons are triangulated.
///
/// The import is as lenient as the tools that show such files (assimp's viewer, Blender, Gazebo)
/// about what is not geometry, and strict about the geometry:
/// - cameras or lights that share a name (or whose scene node's name is shared) are renamed to
///   unique names, and so are bones that share a name in one mesh (assimp's data-structure
///   validation refuses both); a camera or light without a scene node of its name is dropped;
/// - when assimp's validation still refuses the file for its cameras, lights, animations,
///   embedded textures, bones or materials (none of which rope uses), they are dropped and the
///   file read again;
/// - an OBJ whose material library is missing loads without its materials.
/// Each of these adds one line to `warnings` saying what was renamed or ignored.
/// The geometry is checked before it is used: assimp's data-structure validation runs before any
/// post-processing step (a face index out of range fails the import instead of crashing assimp's
/// post-processing), every node, mesh and vertex index is checked again while merging, and the
/// file size, vertex and triangle counts are capped (limits::kMaxMeshFileBytes,
/// kMaxMeshVertices, kMaxMeshTriangles). assimp runs in a child process, so a crash, abort or
/// hang inside it is an InputError too.
/// @param warnings when not null, set to what the import renamed or ignored (empty when nothing);
///        each line is a sentence without the file name.
/// @throws InputError for a missing, unreadable, unparsable or damaged file, a file over a cap
///         (naming the limit), a file without triangles, a non-finite vertex, or running out of
///         memory while loading; the message names the file.
TriangleMesh loadMesh(const std::string& path, std::vector<std::string>* warnings = nullptr);

/// Writes the mesh as binary little-endian PLY (float x y z, uchar-count int indices), with a fixed
/// header and no timestamps, so equal meshes give equal bytes; whole or not at all (atomic_file.h).
/// @throws InputError when an index is out of range; OutputError when the file cannot be written.
void savePly(const TriangleMesh& mesh, const std::string& path);

}  // namespace rope::sim
