#pragma once
// The flight as pictures: the scene of the renders (the paper's Fig. 4), the views rope_fly
// renders, and scene.glb.

#include "rope/render/scene.h"
#include "rope/render/view_plan.h"

#include <cstdint>
#include <vector>

namespace rope::sim {

struct FlyRun;

/// The scene of the paper's Fig. 4: the stope, tree A (green), tree B (pink), the flown trajectory
/// (cyan), the raw path (grey), the rope path (white), home and mission end (spheres of at least
/// 9 px radius, drawn on top); with `voxels`, the occupied OctoMap cells too.
[[nodiscard]] render::Scene flightScene(const FlyRun& run, bool voxels);

/// What rope_fly renders: the view plan (render::planViews on the mesh's bounds, the mission's
/// layers and the occupied cells), the mission scene with the mesh cropped to the plan, and the
/// map panel's scene (occupied cells, no mesh, the plan's cut plane; coloured by height on a
/// flat world).
struct FlightViews {
  render::ViewPlan plan;
  render::Scene scene;
  render::Scene map_scene;
};
/// @param aspect the images' width / height
[[nodiscard]] FlightViews flightViews(const FlyRun& run, double aspect);

/// The flight as one glTF 2.0 binary (scene.glb; render::encodeGlb): nodes `mesh` (the true mesh),
/// `map` (the occupied OctoMap cells as one merged surface), `tree_a`, `tree_b`, `first_path`,
/// `rope_path`, `trajectory` (with the per-sample attributes `_TIME`, simulated seconds, and
/// `_CLEARANCE`, metres from the UAV centre to the true mesh), `replan_<i>` (the path of plans[i],
/// i >= 1, when it has one), `home`, `mission_end`; in the renders' colours (replans orange). The
/// scene's extras hold the plan events (`events`: time, query, status, cost) and the mission's
/// figures the viewer shows. The same flight gives the same bytes.
[[nodiscard]] std::vector<std::uint8_t> flightGlb(const FlyRun& run);

}  // namespace rope::sim
