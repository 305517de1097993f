#pragma once
// Small helpers the flight outputs share: paths in the output folder, fixed-point figures, and
// what the first plan and its delta were.

#include "rope/sim/flight/flight.h"

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <string>

namespace rope::sim {

struct FlyRun;

namespace fly {

/// `dir`/`name`.
[[nodiscard]] std::string join(const std::string& dir, const std::string& name);

/// `v` with `digits` digits after the point.
[[nodiscard]] std::string fixed(double v, int digits);

/// "x, y, z" with two digits each.
[[nodiscard]] std::string xyz(const Eigen::Vector3d& p);

/// [x, y, z].
[[nodiscard]] nlohmann::json vec3Json(const Eigen::Vector3d& p);

/// The return plan (the first), or null when the flight planned none.
[[nodiscard]] const PlanAttempt* firstPlan(const FlightReport& report);

/// The delta a plan used: the scenario's, or with delta auto the one its search chose (0: none).
[[nodiscard]] double plannedDelta_m(const FlyRun& run, const PlanAttempt* plan);

/// "0.60 m", or with delta auto "auto: 0.30 m" (the plan's choice) or "auto".
[[nodiscard]] std::string deltaText(const FlyRun& run, const PlanAttempt* plan);

}  // namespace fly
}  // namespace rope::sim
