#pragma once
/// @file
/// The plain geometry rope::render draws: a triangle mesh (the stope), voxel sets (OctoMap
/// occupied cells), line sets (tree edges), polylines (paths) and markers (home, mission end).
/// Every layer has a name and can be toggled. Nothing here knows about Bullet, OctoMap or the
/// planner: the binaries adapt their types to these.

#include <Eigen/Core>

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace rope::render {

/// A linear RGB colour, each channel in [0, 1].
struct Color {
  float r = 0.0F;
  float g = 0.0F;
  float b = 0.0F;

  friend bool operator==(const Color&, const Color&) = default;
};

/// The named colours of the paper's Fig. 4 and of our report.
namespace colors {
inline constexpr Color kBackground{0.07F, 0.08F, 0.11F};     ///< dark blue-black
inline constexpr Color kStope{0.66F, 0.60F, 0.52F};          ///< rock, shaded by the headlight
inline constexpr Color kVoxel{0.42F, 0.56F, 0.78F};          ///< OctoMap occupied cells
inline constexpr Color kTreeA{0.10F, 0.80F, 0.20F};          ///< tree A edges (green)
inline constexpr Color kTreeAShortcut{0.62F, 1.00F, 0.55F};  ///< rope shortcuts of tree A
inline constexpr Color kTreeB{1.00F, 0.35F, 0.70F};          ///< tree B edges (pink)
inline constexpr Color kRawPath{0.62F, 0.62F, 0.62F};        ///< first feasible path (dim white)
inline constexpr Color kRopePath{1.00F, 1.00F, 1.00F};       ///< RRT-Rope shortened path (white)
inline constexpr Color kHome{1.00F, 0.82F, 0.00F};           ///< home, the goal q_G (yellow)
inline constexpr Color kMissionEnd{0.70F, 0.05F, 0.20F};     ///< mission end, the start q_I
inline constexpr Color kTrajectory{0.20F, 0.75F, 0.95F};     ///< the flown trajectory (cyan)
inline constexpr Color kText{0.92F, 0.92F, 0.92F};           ///< report text
}  // namespace colors

/// An axis-aligned box in metres. Empty when min > max on any axis.
struct Box {
  Eigen::Vector3d min{1e300, 1e300, 1e300};
  Eigen::Vector3d max{-1e300, -1e300, -1e300};

  [[nodiscard]] bool empty() const { return (min.array() > max.array()).any(); }
  void extend(const Eigen::Vector3d& p) {
    min = min.cwiseMin(p);
    max = max.cwiseMax(p);
  }
  void extend(const Box& b) {
    if (!b.empty()) {
      extend(b.min);
      extend(b.max);
    }
  }
  [[nodiscard]] Eigen::Vector3d center() const { return 0.5 * (min + max); }
  [[nodiscard]] Eigen::Vector3d size() const { return max - min; }
  /// This box grown by `m` metres on every side (shrunk for m < 0); an empty box stays empty.
  [[nodiscard]] Box grown(double m) const {
    if (empty()) return *this;
    Box b;
    b.min = (min.array() - m).matrix();
    b.max = (max.array() + m).matrix();
    return b;
  }
  /// The part of this box inside `b` (empty when they do not overlap).
  [[nodiscard]] Box intersection(const Box& b) const {
    Box r;
    if (empty() || b.empty()) return r;
    r.min = min.cwiseMax(b.min);
    r.max = max.cwiseMin(b.max);
    return r;
  }
  /// True when `b` is empty or lies inside this box.
  [[nodiscard]] bool contains(const Box& b) const {
    return b.empty() || (!empty() && (b.min.array() >= min.array()).all() &&
                         (b.max.array() <= max.array()).all());
  }
};

/// A triangle mesh, e.g. the stope.
/// @pre Triangles are wound counter-clockwise when seen from the free space, so that the face
///      normal (b - a) x (c - a) points into the free space (into the cavity of a stope). Use
///      flipWinding() on a mesh wound the other way.
struct TriangleMesh {
  std::string name = "mesh";
  std::vector<Eigen::Vector3f> vertices;   ///< metres
  std::vector<Eigen::Vector3i> triangles;  ///< indices into vertices
  /// Per-vertex unit normals for smooth shading; computed by computeNormals() (or by the
  /// renderer when left empty).
  std::vector<Eigen::Vector3f> normals;
  Color color = colors::kStope;
  bool visible = true;
  /// When non-empty, only the part of the mesh inside this box is drawn (six clip planes), e.g.
  /// to keep the rest of a large mine from hiding a mission framed in one corner of it. Lines,
  /// paths and markers are never cropped.
  Box crop;

  /// Area-weighted per-vertex normals from the face normals. @throws InputError as validate().
  void computeNormals();
  /// Reverses every triangle's winding (and the normals, when present).
  void flipWinding();
  /// Signed volume enclosed by the triangles, m^3 (sum of a . (b x c) / 6): positive when the
  /// face normals point out of the enclosed volume, negative when they point into it.
  /// @pre The mesh is closed (watertight) for the value to be a volume.
  [[nodiscard]] double signedVolume() const;
  /// For a closed mesh bounding a cavity (a stope, seen from inside): flips the winding when the
  /// normals point out of the enclosed volume, so that they point into the free space as
  /// required. Returns true when it flipped. @throws InputError as validate().
  bool orientIntoCavity();
  /// @throws InputError naming the field ("<name>.vertices[i]", "<name>.triangles[i]") and value
  ///         for a non-finite vertex, an index out of range, or normals of the wrong count.
  void validate() const;
  /// Bounds of the vertices, clipped to `crop` when it is non-empty.
  [[nodiscard]] Box bounds() const;
};

/// Axis-aligned cubes of one edge length, e.g. OctoMap occupied voxels at one depth (for a pruned
/// tree, one set per depth, all with the same name so that they toggle together). Drawn as lit
/// cubes; faces shared by two voxels of the set and faces turned away from the camera are not
/// drawn. Memory while drawing: at most 336 bytes per voxel (isolated voxels).
struct VoxelSet {
  std::string name = "voxels";
  std::vector<Eigen::Vector3d> centers;  ///< metres
  double size_m = 0.1;                   ///< cube edge
  Color color = colors::kVoxel;
  /// Per-voxel colours; empty means `color` for all, else one per centre.
  std::vector<Color> colors;
  bool visible = true;

  /// @throws InputError for size_m <= 0 or non-finite, a non-finite centre, or a colour count
  ///         that is neither 0 nor the centre count.
  void validate() const;
  [[nodiscard]] Box bounds() const;
  /// Sets per-voxel colours ramping linearly from `low` at the lowest centre to `high` at the
  /// highest (all `low` when they are level), as OctoMap viewers colour by height.
  void colorByHeight(const Color& low, const Color& high);
  /// The same with an explicit height range (metres), so that several sets (one per OctoMap leaf
  /// size) share one ramp; heights outside [z_low_m, z_high_m] take the end colours.
  void colorByHeight(const Color& low, const Color& high, double z_low_m, double z_high_m);
};

/// Independent segments, e.g. the edges of an RRT tree.
struct LineSet {
  std::string name = "lines";
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> segments;  ///< metres
  Color color = colors::kTreeA;
  float width_px = 2.0F;  ///< in output image pixels
  bool visible = true;
  /// Drawn after everything else without depth test: never hidden by walls or voxels.
  bool on_top = false;

  /// @throws InputError for width_px <= 0 or non-finite, or a non-finite end point.
  void validate() const;
  [[nodiscard]] Box bounds() const;
};

/// A connected path through its waypoints.
struct Polyline {
  std::string name = "path";
  std::vector<Eigen::Vector3d> points;  ///< metres
  Color color = colors::kRopePath;
  float width_px = 4.0F;  ///< in output image pixels
  bool visible = true;
  /// Drawn after everything else without depth test: never hidden by walls or voxels.
  bool on_top = false;

  /// @throws InputError for width_px <= 0 or non-finite, or a non-finite point.
  void validate() const;
  [[nodiscard]] Box bounds() const;
};

/// Points drawn as lit spheres, e.g. home and mission end.
struct MarkerSet {
  std::string name = "markers";
  std::vector<Eigen::Vector3d> points;  ///< metres
  double radius_m = 0.5;
  /// Smallest drawn radius in output image pixels: a sphere whose radius_m would look smaller
  /// (a far camera framing a large mine) is drawn larger, at this radius on the image, so that it
  /// stays visible at any scale. 0: radius_m only.
  float min_radius_px = 0.0F;
  Color color = colors::kHome;
  bool visible = true;
  /// Drawn after everything else without depth test: never hidden by walls or voxels.
  bool on_top = false;

  /// @throws InputError for radius_m <= 0 or non-finite, min_radius_px < 0 or non-finite, or a
  ///         non-finite point.
  void validate() const;
  [[nodiscard]] Box bounds() const;
};

/// Everything to draw. Layers are drawn in this order: meshes, voxels, lines, polylines, markers;
/// then the layers marked on_top (lines, polylines, markers) without depth test. Lines and
/// polylines are hidden by meshes, voxels and markers but hide none of them, nor each other:
/// where two line layers overlap, the later one shows (the rope path over the trajectory).
struct Scene {
  std::vector<TriangleMesh> meshes;
  std::vector<VoxelSet> voxels;
  std::vector<LineSet> lines;
  std::vector<Polyline> polylines;
  std::vector<MarkerSet> markers;
  /// An explicit cut-away plane (a, b, c, d) for this scene: meshes and voxels where
  /// a x + b y + c z + d < 0 are removed, and it replaces the renderer's RenderOptions::cut_away
  /// (no back-face culling, no near-half plane). E.g. (0, 0, -1, z) removes everything above the
  /// height z: the ceilings of a flat mine seen from the top. nullopt: RenderOptions::cut_away.
  std::optional<Eigen::Vector4d> cut_plane;

  /// Shows or hides every layer called `name`.
  /// @throws InputError naming "layer" and `name` when no layer has that name.
  void setVisible(const std::string& name, bool visible);
  /// Shows only the layers called `name` (hides all others).
  /// @throws InputError naming "layer" and `name` when no layer has that name.
  void showOnly(const std::string& name);
  /// Validates every layer (see each layer's validate()) and the cut plane.
  /// @throws InputError naming "cut_plane" for a non-finite plane or a zero normal.
  void validate() const;
  /// Bounds of the visible layers (empty box when nothing is visible).
  [[nodiscard]] Box bounds() const;
};

}  // namespace rope::render
