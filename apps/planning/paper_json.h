#pragma once
// The delta model that rope_paper fits for `delta: auto`, as JSON.

#include "paper_experiments.h"
#include "rope/records/experiment.h"

#include <nlohmann/json.hpp>

#include <vector>

namespace rope::paper {

/// The delta model of `delta: auto` (rope/sim/scenario/delta_model.h) fitted on the delta
/// experiment: per planner (rrt-rope, rrt-rope-escape), world (its query's straight distance,
/// `start_goal_m`) and speed of config.speeds_mps, delta* = the delta of least mean g_t over the
/// seeds, as Figs. 10-11 show it for rrt-rope.
/// {"format": "rope-delta-model", "version": 1, "fitted_from": {...}, "points": [{"planner",
/// "world", "distance_m", "speed_mps", "delta_m", "g_t_s"}, ...]}; no points without delta runs.
[[nodiscard]] nlohmann::json deltaModelJson(const std::vector<rope::sim::RunRecord>& runs,
                                            const PaperConfig& config,
                                            const std::vector<double>& start_goal_m);

}  // namespace rope::paper
