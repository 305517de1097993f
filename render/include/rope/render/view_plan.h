#pragma once
/// @file
/// Which views to render of a mission in a mine, chosen by the shapes involved: the box framed
/// (the mission and the mapped region around it, not the whole mesh), the crop that keeps the rest
/// of a large mesh from hiding it, the view directions (a flat mine gets no level side view, which
/// would be a strip) and the map panel's view and cut-away (the whole mapped mine).

#include "rope/render/camera.h"
#include "rope/render/scene.h"

#include <Eigen/Core>

#include <optional>
#include <string>
#include <vector>

namespace rope::render {

/// The shape of a world's bounding box.
enum class WorldShape {
  kCompact,  ///< neither flat nor tall (a room, a stope of similar extents)
  /// The thinnest extent is vertical and much smaller than both horizontal ones (a level of
  /// drifts): a level side view of it is a strip.
  kFlat,
  /// The vertical extent is much larger than both horizontal ones (a deep stope, a shaft).
  kTall,
};

/// "compact", "flat", "tall".
[[nodiscard]] std::string toString(WorldShape shape);

/// Classifies `box`: kFlat when its height is at most `ratio` times the smaller horizontal extent,
/// kTall when both horizontal extents are at most `ratio` times its height, else kCompact.
/// @throws InputError naming "box" for an empty or non-finite box, "ratio" outside (0, 1).
[[nodiscard]] WorldShape classifyShape(const Box& box, double ratio = 0.25);

/// Settings of planViews. Distances in metres.
struct ViewPlanOptions {
  double aspect = 4.0 / 3.0;  ///< image width / height
  double fov_y_deg = 40.0;
  /// How far around the mission the mapped region is framed: the frame is the mission box plus
  /// the part of the mapped region within min(context_m, context_fraction x the mission box's
  /// largest extent) of it, so that a small mission is not lost in its surroundings.
  double context_m = 6.0;
  double context_fraction = 0.25;
  double pad_m = 1.0;         ///< added on every side of the framed box
  double crop_pad_m = 1.5;    ///< the mesh is cropped to the frame grown by this
  double shape_ratio = 0.25;  ///< see classifyShape
  /// Elevation of the view that replaces the level side view of a flat world, degrees.
  double raised_side_elevation_deg = 50.0;
  /// Flat world's map panel: the cut plane's height as a fraction of the mapped region's height
  /// (0 = its floor, 1 = its top); voxels above it (the ceilings) are removed.
  double map_cut_fraction = 0.6;

  /// @throws InputError naming the field for a non-finite value, aspect, fov_y_deg outside
  ///         (0, 180), negative distances, context_fraction or shape_ratio outside (0, 1), the
  ///         elevation outside
  ///         (0, 90) or map_cut_fraction outside (0, 1].
  void validate() const;
};

/// One view: where it goes and what it shows.
struct PlannedView {
  /// "side", "top", "oblique" or "map": the output file is render_<slot>.png.
  std::string slot;
  /// What the view is, for the report's caption, e.g. "top view" or "side view raised 50 deg
  /// (flat mine)".
  std::string caption;
  Camera camera;
};

/// The plan: views, frame and crop, for one image aspect.
struct ViewPlan {
  WorldShape shape = WorldShape::kCompact;  ///< of the world box
  /// The box the three mission views frame: the mission plus the mapped region within
  /// context_m of it, grown by pad_m, and within the world grown by pad_m.
  Box frame;
  /// Meshes are to be cropped to this box (TriangleMesh::crop); empty when the crop would keep
  /// the whole world anyway.
  Box crop;
  /// "side", "top", "oblique", in this order. On a compact world: the level side view across
  /// the frame's longer horizontal axis, the top view with that axis across the image, the
  /// oblique preset. On a flat world the "side" slot holds the side direction raised to
  /// raised_side_elevation_deg (a level side view would be a strip). On a tall world the "top"
  /// slot holds the level side view along the other horizontal axis (looking down a shaft
  /// shows a small square).
  std::vector<PlannedView> views;
  /// The map panel (slot "map"): the whole mapped region. A flat world is seen from the top
  /// with `map_cut_plane` removing the ceilings above map_cut_fraction of the mapped height;
  /// otherwise from the oblique direction with the renderer's cut-away (map_cut_plane empty).
  PlannedView map;
  std::optional<Eigen::Vector4d> map_cut_plane;
};

/// Plans the views of a mission.
/// @param world    bounds of the whole world mesh (its shape picks the views)
/// @param mission  bounds of what the mission drew: planned paths, the flown trajectory, the
///                 trees, home and mission end; may be empty (then the mapped region, else the
///                 world, is framed)
/// @param mapped   bounds of the mapped region (e.g. the OctoMap's occupied cells); may be empty
/// @throws InputError naming "world" when the world box is empty or non-finite, or a field of
///         `options`.
[[nodiscard]] ViewPlan planViews(const Box& world, const Box& mission, const Box& mapped,
                                 const ViewPlanOptions& options = {});

}  // namespace rope::render
