#pragma once
/// @file
/// Options that turn a mesh as published into the world rope flies in: the up axis, a scale, a
/// rigid transform, dropping stray components, and the winding (rope's triangles face the free
/// space). The scenario's `mesh_options:` block (scenario.h) and the `--up-axis`,
/// `--flip-winding`, `--mesh-scale`, `--min-component-triangles` flags of the binaries that load
/// scenarios fill them in; applyMeshOptions applies them after loadMesh.

#include "rope/sim/mesh/mesh.h"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace rope::sim {

/// The axis of the mesh, as loadMesh returns it, that points up.
enum class UpAxis { kX, kY, kZ, kMinusX, kMinusY, kMinusZ };

/// "x", "y", "z", "-x", "-y", "-z".
[[nodiscard]] std::string toString(UpAxis axis);
/// Parses toString's names (also "+x", ...). @throws InputError (file, field, text) otherwise.
[[nodiscard]] UpAxis parseUpAxis(const std::string& text, const std::string& file = {},
                                 const std::string& field = "mesh_options.up_axis");
/// The rotation that turns the given axis into +Z, the smallest one: about X for +-y (+90 deg
/// for y: (x, y, z) -> (x, -z, y); -90 for -y, which undoes loadMesh's COLLADA Y-up turn),
/// about Y for +-x, 180 deg about X for -z.
[[nodiscard]] Eigen::Matrix3d upAxisRotation(UpAxis axis);

/// How to treat the triangles' winding.
enum class FlipWinding {
  kFalse,  ///< keep the winding as loaded (a mesh that faces the rock gets a warning)
  kTrue,   ///< reverse every triangle
  /// Orient every edge-connected piece consistently (CGAL's orient_polygon_soup, after
  /// repair_polygon_soup), then reverse everything when the mesh faces the rock: decided by the
  /// sign of the winding number at the scenario's free points (home, route, mission_end) that
  /// the mesh encloses (|w| > 1/2), else by the signed volume when it does not depend on where
  /// it is measured, else left as it is (with a warning).
  kAuto,
};
[[nodiscard]] std::string toString(FlipWinding flip);
/// "auto", "true", "false". @throws InputError (file, field, text) otherwise.
[[nodiscard]] FlipWinding parseFlipWinding(const std::string& text, const std::string& file = {},
                                           const std::string& field = "mesh_options.flip_winding");

/// What the mesh's surfaces enclose, which decides the side of them that is free space.
enum class MeshEncloses {
  /// A mine's cavity (rope's own worlds, most mine scans): free space is where the surface wraps
  /// round the point, |winding number| > 1/2.
  kFreeSpace,
  /// Solid rock bodies standing in open space (pillars, walls, a floor slab, as Gazebo worlds
  /// model a room-and-pillar level): free space is outside them, |winding number| < 1/2, and
  /// the region bounds it.
  kRock,
};
[[nodiscard]] std::string toString(MeshEncloses encloses);
/// "free_space", "rock". @throws InputError (file, field, text) otherwise.
[[nodiscard]] MeshEncloses parseMeshEncloses(const std::string& text, const std::string& file = {},
                                             const std::string& field = "mesh_options.encloses");

/// The options, applied in this order: up axis, scale, rotation, translation (so
/// p' = R_rot * (scale * R_up * p) + translation, metres), dropping components, winding.
struct MeshOptions {
  UpAxis up_axis = UpAxis::kZ;
  FlipWinding flip_winding = FlipWinding::kFalse;
  double scale = 1.0;  ///< metres per mesh unit, > 0
  /// Rigid transform after the up axis and the scale: rotation as roll, pitch, yaw in degrees
  /// (about X, then Y, then Z of the fixed frame: R = Rz(yaw) Ry(pitch) Rx(roll)), translation in
  /// metres.
  Eigen::Vector3d rotation_rpy_deg = Eigen::Vector3d::Zero();
  Eigen::Vector3d translation_m = Eigen::Vector3d::Zero();
  /// Drop edge-connected components with fewer triangles than this (0: keep all). The largest
  /// component is always kept.
  std::size_t min_component_triangles = 0;
  /// Drop components whose bounding-box diagonal is shorter than this, metres after scaling
  /// (0: keep all). The largest component is always kept.
  double min_component_size_m = 0.0;
  /// What the surfaces enclose (the side that is free space); kRock wants a region.
  MeshEncloses encloses = MeshEncloses::kFreeSpace;

  /// @throws InputError (file `where`, field "mesh_options.<name>") on a non-positive or
  ///         non-finite scale, non-finite transform values or a negative size.
  void validate(const std::string& where = {}) const;
  /// Whether every option is at its default (the mesh is used as loaded).
  [[nodiscard]] bool identity() const;
  /// The affine map of the geometric options.
  [[nodiscard]] Eigen::Affine3d transform() const;
};

/// What applyMeshOptions did and what it found.
struct MeshOptionsReport {
  std::size_t components = 0;  ///< edge-connected components before dropping
  std::size_t dropped_components = 0;
  std::size_t dropped_triangles = 0;
  bool repaired = false;                 ///< CGAL repair and orientation ran (flip_winding: auto)
  std::size_t removed_triangles = 0;     ///< degenerate or duplicate triangles the repair removed
  std::size_t reoriented_triangles = 0;  ///< triangles the consistent orientation turned round
  bool flipped = false;                  ///< every triangle was reversed
  /// How the orientation was decided ("winding number at 3 of 3 free points", "signed volume",
  /// ...), for the messages.
  std::string orientation_basis;
  /// Sum over the enclosed free points of sign(w) (rope's sign), before any flip; 0 if none.
  int free_point_votes = 0;
  /// Problems the options did not fix, each naming the option that would.
  std::vector<std::string> warnings;
};

/// Applies the options to a loaded mesh. `free_points` are points the user says are in the free
/// space (the scenario's home, route and mission_end, in the transformed frame); they decide
/// flip_winding: auto, and a mesh found to face the rock or to be badly tagged while the options
/// do not fix it gets a warning naming the option.
/// @throws InputError (file `where`) when the options are invalid or nothing is left.
[[nodiscard]] TriangleMesh applyMeshOptions(TriangleMesh mesh, const MeshOptions& options,
                                            const std::vector<Eigen::Vector3d>& free_points = {},
                                            MeshOptionsReport* report = nullptr,
                                            const std::string& where = {});

}  // namespace rope::sim
