#pragma once
/// @file
/// Triangle meshes of the stope worlds: loading (any format assimp reads) and binary PLY output.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <string>
#include <vector>

namespace rope::sim {

/// An indexed triangle mesh in the world frame: metres, Z up.
struct TriangleMesh {
  std::vector<Eigen::Vector3f> vertices;   ///< metres, world frame, Z up
  std::vector<Eigen::Vector3i> triangles;  ///< vertex indices, wound counter-clockwise seen from the
                                           ///< free space, so (b-a)x(c-a) faces the free space

  /// Axis-aligned bounds of the vertices (empty box when there are none).
  [[nodiscard]] Eigen::AlignedBox3d bounds() const;
};

/// Loads any mesh assimp reads (PLY, OBJ, STL, DAE, ...), merging all meshes with their node
/// transforms and joining identical vertices. The file's unit scale and up axis are honoured:
/// COLLADA `<unit meter=..>` and `<up_axis>` (assimp applies the unit and turns every COLLADA scene
/// Y up; we turn it back to Z up), and assimp's `UnitScaleFactor` / `UpAxis` / `UpAxisSign`
/// metadata where a format sets them (FBX). Formats without such information are taken as metres,
/// Z up. Points and lines are dropped; polygons are triangulated.
/// @throws InputError for a missing, unreadable or unparsable file, a file without triangles, or a
///         non-finite vertex; the message names the file.
TriangleMesh loadMesh(const std::string& path);

/// Writes the mesh as binary little-endian PLY (float x y z, uchar-count int indices), with a fixed
/// header and no timestamps, so equal meshes give equal bytes.
/// @throws InputError when the file cannot be written or an index is out of range.
void savePly(const TriangleMesh& mesh, const std::string& path);

}  // namespace rope::sim
