#pragma once
/// @file
/// The delta model of `delta: auto` on disk: delta* fitted offline, per
/// query distance and UAV speed (planner::DeltaModel). rope_paper writes one from its delta
/// experiment (`DIR/delta_model.json`); `worlds/delta_model.json` is the committed one, which
/// the committed scenarios use.
///
/// The file is JSON (read with yaml-cpp, of which JSON is a subset):
///   {"format": "rope-delta-model", "version": 1,
///    "points": [{"planner": P, "distance_m": D, "speed_mps": V, "delta_m": X, ...}, ...], ...}
/// Other keys (the fit's provenance, a point's world and g_t) are kept for readers and ignored.

#include "rope/planner/rrt_rope_auto.h"

#include <string>

namespace rope::sim {

/// The file name that a scenario's `delta_m: auto` looks for beside the scenario when its
/// `planner.delta_model` names none.
inline constexpr const char* kDeltaModelFileName = "delta_model.json";

/// A delta model's points for one planner, and the planners it has points for.
struct DeltaModelFile {
  planner::DeltaModel model;  ///< empty when the file has no point for the planner asked
  std::string planners;       ///< every planner of the file, comma-separated, for messages
};

/// Reads and validates a delta model, keeping the points of `planner` (a point's "planner",
/// "rrt-rope" when it names none: delta* depends on the planner's times, so one fitted on a
/// planner says nothing of another).
/// @throws InputError naming `file` and the field (`points[3].delta_m`): a missing or unreadable
///         file, not JSON, another format or version, no points or more than 10,000, a value
///         not a positive finite number, a delta outside limits::kDelta_m (as --delta), a
///         planner that is not a non-empty string, two points of one planner at one (distance,
///         speed).
[[nodiscard]] DeltaModelFile readDeltaModel(const std::string& file, const std::string& planner);

}  // namespace rope::sim
