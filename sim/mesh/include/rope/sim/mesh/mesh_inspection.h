#pragma once
/// @file
/// What a mesh is made of, before rope flies in it: size, bounds, connected components, holes,
/// non-manifold edges, orientation and the up axis, and the scenario options (`mesh_options:`,
/// `region:`, see scenario.h) that would fix what is wrong. `rope_mesh inspect` prints it.

#include "rope/sim/mesh/mesh.h"
#include "rope/sim/mesh/mesh_options.h"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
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

/// What a mesh file says about its own frame, read from the file itself (not from what the
/// importer made of it): COLLADA's <asset> <up_axis> and <unit>, FBX's GlobalSettings UpAxis,
/// UpAxisSign and UnitScaleFactor. OBJ, PLY and STL carry no such tag.
struct MeshFileTag {
  std::string format;    ///< "COLLADA", "FBX", "OBJ", "PLY", "STL", else the extension
  bool can_tag = false;  ///< the format has an up-axis tag (COLLADA, FBX)
  /// As the file writes it: "Z_UP", "Y_UP", "X_UP" (COLLADA), "+Y", "-Z", ... (FBX); empty when
  /// the file says nothing (COLLADA's default is then Y_UP).
  std::string up_axis;
  std::optional<double> unit_m;  ///< metres per file unit, when the file says
  std::string unit_name;         ///< COLLADA's <unit name="...">, when given
};

/// Reads the tag from the header part of the file (its first 1 MiB: COLLADA's <asset> element,
/// FBX's GlobalSettings, ASCII or binary). Never throws: an unreadable file gives the format alone.
[[nodiscard]] MeshFileTag readMeshFileTag(const std::string& file);

/// The evidence for one candidate up axis: the mesh's axis (as inspected) that would point up.
/// Up-facing faces have their normal within 25 deg of the axis; heights are along the axis, 0 at
/// the bounds' lowest point and 1 at their highest.
struct UpAxisEvidence {
  UpAxis axis = UpAxis::kZ;
  double up_facing_m2 = 0.0;      ///< area of the faces whose normal is within 25 deg of +axis
  double up_facing_height = 0.0;  ///< their area-weighted mean height along the axis
  double level_m2 = 0.0;          ///< area of the faces within 10 deg of +axis (level ground)
  double largest_patch_m2 = 0.0;  ///< the largest edge-connected patch of them
  double largest_patch_height = 0.0;
  /// With this axis up and the orientation the hint assumes (UpAxisHint::inside_out): (floor
  /// area - roof area) / their sum, the same of the largest patches, each in [-1, 1].
  double floor_over_roof = 0.0;
  double patch_floor_over_roof = 0.0;
  double level_floor_over_roof = 0.0;  ///< the same of the level (10 deg) areas
  /// Where the largest floor patch lies: 1 - 2 x its height, in [-1, 1] (1: at the bottom).
  double floor_low = 0.0;
  /// Floors against roofs in one number, in [-1, 1]: the mean of the three floor_over_roof
  /// figures and of half the floor_low difference to the opposite axis (the largest floor lies
  /// at the bottom of the mine, the largest roof seldom at its top).
  double sign = 0.0;
  double score = 0.0;  ///< pair score + sign: the combined evidence, higher is likelier
};

/// Which axis of the mesh (as inspected) points up, from evidence, area-weighted throughout.
/// The vertical axis pair is scored by the share of the area that is near-horizontal for it
/// (floors and roofs) and that is level (within 10 deg: floors are the flattest ground), by how
/// distinct the normals' second moment along it is from the other two (the axis of a flat
/// stope's floor and back, or of a shaft), by how lopsided its floors and roofs are (a roofless
/// mine has floors only; an opening across such an axis is its open top, not a tile end), by the
/// flatness rule (a flat mine's thinnest extent is
/// vertical) and by the openings (a tile end's boundary loop lies in a vertical plane: the axis
/// across it is not vertical). The sign by floors against roofs: rope's triangles face the free space, so a floor
/// faces up, and floors are the larger and the better connected surfaces (a roofless mine has no
/// roof, a level's floor runs on through its doorways and drifts, a back is arched). An open mesh
/// whose orientation the signed volume cannot tell is also tried inside out; the floor is then
/// the large near-horizontal surface that lies at the bottom, the walls rising from it.
struct UpAxisHint {
  std::array<UpAxisEvidence, 6> axes;  ///< in UpAxis order: x, y, z, -x, -y, -z
  /// Per axis pair (0 x, 1 y, 2 z): the share of the area within 25 deg of horizontal for it,
  /// whether it is the thinnest extent of a flat mesh, the share of the openings' area that lies
  /// across it, and the pair's combined score.
  std::array<double, 3> horizontal_share{};
  /// The normals' second moment along the axis (sum of area x n_i^2 over the area; the three sum
  /// to 1): large for the vertical of a flat mine (floors and roofs), small along a tube's axis.
  std::array<double, 3> normal_moment{};
  std::array<double, 3> level_share{};  ///< the share of the area within 10 deg of the axis
  std::array<bool, 3> thinnest{};
  std::array<double, 3> openings_across{};
  std::array<double, 3> pair_score{};
  std::size_t opening_loops = 0;  ///< boundary loops (openings) found
  /// The orientation the hint assumes: faces the rock, told by the signed volume or, for an open
  /// mesh it leaves undetermined, by where the floors lie.
  bool inside_out = false;
  bool inside_out_inferred = false;  ///< inside_out came from the floors, not the signed volume
  std::optional<int> vertical;       ///< the vertical axis pair (0 x, 1 y, 2 z), when clear
  std::optional<UpAxis> axis;        ///< the recommendation, when the evidence is clear
  double confidence = 0.0;           ///< in [0, 1]
  std::string reason;                ///< why this axis, or why it cannot tell
};

/// Computes the hint on a (welded) mesh; `orientation` is the signed volume's verdict on it.
[[nodiscard]] UpAxisHint hintUpAxis(const TriangleMesh& mesh, MeshOrientation orientation);

/// What the mesh was inspected after: the options and the region of the command line, so that
/// the suggestion repeats them, merged with what the inspection recommends.
struct InspectionGiven {
  MeshOptions options;  ///< applied to the loaded mesh before the inspection
  /// Each region flag as given (--region-min, --region-max, --floor-z, --ceiling-z), in the
  /// frame after `options`.
  std::optional<Eigen::Vector3d> region_min;
  std::optional<Eigen::Vector3d> region_max;
  std::optional<double> floor_z;
  std::optional<double> ceiling_z;
  [[nodiscard]] bool anyRegion() const { return region_min || region_max || floor_z || ceiling_z; }
};

/// One edge-connected component.
struct MeshComponent {
  std::size_t triangles = 0;
  Eigen::AlignedBox3d bounds;
  double area_m2 = 0.0;
  double signed_volume_m3 = 0.0;  ///< about the component's bounds centre
  std::size_t boundary_edges = 0;
  bool closed = false;  ///< no boundary, non-manifold or inconsistently wound edge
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
  bool closed = false;                    ///< MeshTopology::closed()
  std::vector<MeshComponent> components;  ///< largest first (triangleComponents' order)
  /// Signed volume about the bounds centre, and about the bounds' lowest corner: equal for a
  /// closed mesh; their relative difference measures how open the mesh is.
  double signed_volume_m3 = 0.0;
  double signed_volume_corner_m3 = 0.0;
  MeshOrientation orientation = MeshOrientation::kUndetermined;
  /// The thinnest extent's axis ('x', 'y' or 'z'): vertical for a flat mine. Set only when the
  /// mesh is flat, i.e. the thinnest extent is below half the next one.
  std::optional<char> thinnest_axis;
  /// The up-axis hint recommends an axis other than z (the mesh as inspected is not Z up).
  bool up_axis_disagrees = false;
  UpAxisHint up_axis_hint;
  MeshFileTag file_tag;  ///< what the file says (readMeshFileTag), empty for a mesh in memory
  /// Stray components: fewer than 1% of the largest component's triangles, or a bounding-box
  /// diagonal under a tenth of its.
  std::size_t stray_components = 0;
  std::size_t stray_triangles = 0;
  std::size_t largest_stray_triangles = 0;
  /// The typical width of the passages in the mesh's units as inspected (the median distance
  /// from a wall across to the next; nothing when no ray meets a wall). Drifts and stopes are
  /// 2-30 m wide, so a width of hundreds or thousands says centimetres or millimetres.
  std::optional<double> passage_width;
  /// What is wrong, one sentence each, with the option that fixes it.
  std::vector<std::string> findings;
  /// What the mesh was inspected after (the command line's options and region).
  InspectionGiven given;
  /// The scenario options for the file as loaded: the given ones merged with what fixes the
  /// findings (the up axis composed with the given one, the winding's flip with the given flip).
  MeshOptions suggested;
  /// The region to write: the given region flags, and for an open mesh the bounds of its main
  /// components (a quarter of the largest one's area or more: not the rock parts that stick out
  /// past a tile's ends) rounded inwards to 0.1 m, at least 5 cm inside, so that an opening on a
  /// face of those bounds is closed, on the sides the flags leave open; in the frame after
  /// `suggested`, unbounded sides infinite.
  bool suggest_region = false;
  Eigen::AlignedBox3d suggested_region;
  /// Which sides of suggested_region came from the flags as floor_z / ceiling_z (written so).
  bool region_floor_z = false;
  bool region_ceiling_z = false;
};

/// Inspects a mesh (all O(triangles log triangles)).
/// @param mesh the mesh after `given.options` (as applyMeshOptions returns it)
/// @param file the file the mesh came from, for the messages and its own tag (readMeshFileTag)
/// @param given what the mesh was inspected after, repeated in the suggestion
[[nodiscard]] MeshInspection inspectMesh(const TriangleMesh& mesh, const std::string& file = {},
                                         const InspectionGiven& given = {});

/// The suggested options as a YAML fragment (`mesh_options:` and `region:` blocks): the given
/// options and region merged with the fixes, empty when there is nothing to set.
[[nodiscard]] std::string suggestedYaml(const MeshInspection& inspection);

/// The same as the command-line flags of rope_mesh inspect, rope_scenario and rope_fly
/// (`--up-axis y --floor-z 0.20 ...`), empty when there is nothing to set.
[[nodiscard]] std::string suggestedFlags(const MeshInspection& inspection);

}  // namespace rope::sim
