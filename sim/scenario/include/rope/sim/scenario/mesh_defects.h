#pragma once
/// @file
/// A zoo of mesh defects made from rope's own worlds, so that tests cover kinds of mesh and not
/// files: a generated stope (world_generator.h) turned into what users bring from Gazebo, SubT
/// tiles and scans (open, roofless, inside out, mis-tagged, in other units, with stray parts,
/// with duplicate names, in quads). Each defect says what should undo it: the mesh options
/// (mesh_options.h) and the region (scenario.h) that closes its openings, written beside the mesh
/// as a JSON sidecar `<name>.defect.json`.
///
/// Everything depends only on the source mesh, the kind and the seed: the random choices use our
/// own integer hash, numbers are written with std::to_chars (shortest round trip, no locale), so
/// the same inputs give the same bytes.

#include "rope/sim/mesh/mesh.h"
#include "rope/sim/mesh/mesh_options.h"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace rope::sim {

/// The kinds of defect.
enum class DefectKind {
  /// Roof removed (PLY): every edge-connected patch of 4 m^2 or more of triangles facing down
  /// (normal within 60 deg of -z, more than 1 m above the lowest point), every such triangle
  /// wholly above the lowest of them, and the wall fragments that leaves: floor and walls, open
  /// at the top, as a 2-D mine plan extruded for Gazebo. Region: ceiling_z below the rim.
  kRoofless,
  /// Drift ends cut open (PLY): at each horizontal extreme (+-x, +-y) whose last 1.2 m is
  /// narrower than 10 m (a drift, not a stope wall), the triangles there removed. Region: a box,
  /// its sides at the cut ends 0.1 m inside the open rims.
  kOpenEnds,
  /// A hole of radius 1.2 m in the lowest floor, away from the walls, where the seed says (PLY).
  /// Region: floor_z above the hole's rim.
  kFloorHole,
  kInsideOut,       ///< every triangle reversed: faces the rock (PLY)
  kYUp,             ///< turned so that +Y is up, nothing in the file says so (OBJ)
  kCentimetres,     ///< scaled x100, nothing in the file says so (PLY)
  kCentimetresDae,  ///< scaled x100 in a COLLADA file that says <unit meter="0.01"> (DAE)
  kStrayParts,      ///< small disconnected rock chunks and boxes in, under and past the stope (PLY)
  kDupNames,        ///< COLLADA with two cameras, two lights and two materials sharing names (DAE)
  /// OBJ of quads (adjacent triangles with normals within 10 deg making a convex quad, merged)
  /// and a few pentagons (a quad grown by such a triangle), naming a .mtl that does not exist
  kQuads,
};

/// Every kind, in a fixed order.
[[nodiscard]] const std::vector<DefectKind>& allDefectKinds();
/// "roofless", "open-ends", "floor-hole", "inside-out", "y-up", "centimetres",
/// "centimetres-dae", "stray-parts", "dup-names", "quads".
[[nodiscard]] std::string toString(DefectKind kind);
/// One line: what the defect is.
[[nodiscard]] std::string describe(DefectKind kind);
/// Parses toString's names. @throws InputError naming `field` and listing the kinds otherwise.
[[nodiscard]] DefectKind parseDefectKind(const std::string& text,
                                         const std::string& field = "--kind");

/// A region as the scenario format spells it (scenario.h `region:`): any of min, max, floor_z,
/// ceiling_z. In the frame after the mesh options (metres, Z up).
struct DefectRegion {
  std::optional<Eigen::Vector3d> min;
  std::optional<Eigen::Vector3d> max;
  std::optional<double> floor_z;
  std::optional<double> ceiling_z;
};

/// A polygon of the quads kind: vertex indices, wound as TriangleMesh's triangles.
using Polygon = std::vector<int>;

/// A defective mesh and what undoes it.
struct MeshDefect {
  DefectKind kind = DefectKind::kRoofless;
  std::uint64_t seed = 0;
  /// The mesh as the file holds it (file units and axes; the quads kind's triangles are those of
  /// `polygons` fanned). For dup-names, the triangles of the two COLLADA meshes in order.
  TriangleMesh mesh;
  /// The quads kind only: the faces written to the OBJ file (quads, pentagons, left-over
  /// triangles), in order.
  std::vector<Polygon> polygons;
  /// The dup-names kind only: how many of mesh.triangles (the first ones) go to the first of the
  /// two COLLADA meshes.
  std::size_t first_part_triangles = 0;
  /// The mesh options that undo the defect (identity when the file is fine to load as it is).
  MeshOptions options;
  /// The region that closes the openings the defect made, when it made some.
  std::optional<DefectRegion> region;
  /// What was done, one line with its figures ("removed 3 roof patches (2,914 triangles) ...").
  std::string summary;
  std::size_t removed_triangles = 0;  ///< triangles taken out of the source
  std::size_t added_components = 0;   ///< stray parts added
};

/// The file extension a kind is written with: ".ply", ".obj" or ".dae".
[[nodiscard]] std::string defectExtension(DefectKind kind);

/// Makes the defect from a source world mesh (closed, metres, Z up, facing the cavity, as
/// generateWorld returns it).
/// @throws InputError (field "--kind") when the source has nothing the kind needs: no roof patch,
///         no drift end (a horizontal extreme of the mesh narrower than 10 m), no floor away from
///         the walls for a hole.
[[nodiscard]] MeshDefect makeDefect(const TriangleMesh& source, DefectKind kind,
                                    std::uint64_t seed);

/// Where a defect's source came from, for the sidecar.
struct DefectSource {
  std::string world;  ///< e.g. "env2"
  std::uint64_t world_seed = 1;
  double resolution_m = 0.0;  ///< the grid step it was generated with (0: the world's default)
};

/// The sidecar's JSON text (ends with a newline): kind, seed, source, mesh file name, format,
/// summary, the non-default mesh_options, the region (or null), and the same as the command-line
/// flags of rope_scenario propose / rope_fly (`propose_flags`).
[[nodiscard]] std::string defectSidecarJson(const MeshDefect& defect, const DefectSource& source,
                                            const std::string& mesh_file_name);

/// The mesh file's bytes for the defect (PLY, OBJ or COLLADA as the kind says). `name` is the
/// file's base name without extension (the OBJ's missing .mtl and the COLLADA ids derive from it).
[[nodiscard]] std::string defectMeshBytes(const MeshDefect& defect, const std::string& name);

/// The files writeDefect wrote.
struct DefectFiles {
  std::string mesh;
  std::string sidecar;
};

/// Writes `<dir>/<name><extension>` and `<dir>/<name>.defect.json`, each whole or not at all
/// (atomic_file.h), after removing both left by an earlier run, so a run that fails leaves
/// neither stale.
/// @throws OutputError when a file cannot be written.
DefectFiles writeDefect(const MeshDefect& defect, const DefectSource& source,
                        const std::string& dir, const std::string& name);

}  // namespace rope::sim
