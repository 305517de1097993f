#pragma once
// metrics.json: what a flight did, its plans, its map and its timings.

#include <nlohmann/json.hpp>

namespace rope::sim {

struct FlyRun;

/// The metrics.json document (with `mesh_credit` when meshCredit names the scenario's mesh).
[[nodiscard]] nlohmann::json flightMetrics(const FlyRun& run);

}  // namespace rope::sim
