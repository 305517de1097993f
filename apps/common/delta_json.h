#pragma once
// The JSON of a delta search (`delta: auto`, planner::RrtRopeAuto) in rope_fly's metrics.json and
// rope_plan's plan.json.
#include "rope/planner/rrt_rope_auto.h"

#include <nlohmann/json.hpp>

#include <cmath>

namespace rope::sim {

/// {chosen_delta_m, by ("model": the delta model's delta, one candidate; "search"), speed_mps,
/// total_s, g_s, candidates: [{delta_m, ran, status, cost_m, time_s, g_s}]}; an infinite cost
/// or g (no path) is null.
inline nlohmann::json deltaSelectionJson(const planner::DeltaSelection& sel) {
  const auto finite = [](double v) {
    return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json();
  };
  nlohmann::json candidates = nlohmann::json::array();
  for (const planner::DeltaCandidate& c : sel.candidates) {
    candidates.push_back({{"delta_m", c.delta_m},
                          {"ran", c.ran},
                          {"status", c.ran ? planner::toString(c.status) : "not run"},
                          {"cost_m", finite(c.cost_m)},
                          {"time_s", c.time_s},
                          {"g_s", finite(c.g_s)}});
  }
  return {
      {"chosen_delta_m", sel.chosen >= 0 ? nlohmann::json(sel.chosen_delta_m) : nlohmann::json()},
      {"by", sel.by_model ? "model" : "search"},
      {"speed_mps", sel.speed_mps},
      {"total_s", sel.total_s},
      {"g_s", finite(sel.g_s)},
      {"candidates", std::move(candidates)}};
}

}  // namespace rope::sim
