// The --planner flag of the binaries: the registry's names, and a planner made from them with a
// usage error that names what is wrong (header-only; the binaries that include it link
// rope::planner_ompl, which holds the registry).
#pragma once

#include "rope/planner_ompl/planner_registry.h"
#include "rope/sim/core/errors.h"

#include <algorithm>
#include <memory>
#include <stdexcept>
#include <string>

namespace rope::sim {

/// The registry's planner names, comma-separated, for --help and errors.
inline std::string plannerList() {
  std::string names;
  for (const auto& n : planner::plannerNames()) names += (names.empty() ? "" : ", ") + n;
  return names;
}

/// @throws InputError naming where the name came from (--planner, or a scenario file's
/// planner.name) when `name` is not in the registry.
inline void checkPlannerName(const std::string& name, const std::string& file = "",
                             const std::string& field = "--planner") {
  const auto known = planner::plannerNames();
  if (std::find(known.begin(), known.end(), planner::canonicalPlannerName(name)) == known.end()) {
    throw InputError(file, field, name, "unknown planner (known: " + plannerList() + ")");
  }
}

/// The planner `name` of the registry with `config`. A name the registry does not know is an
/// error of where the name came from (`name_file`, `name_field`: "" and "--planner" for the
/// flag); delta auto with a planner that cannot choose its delta is an error of where the auto
/// came from (`delta_file`, `delta_field`: "" and "--delta" for the flag).
inline std::unique_ptr<planner::Planner> makeFlagPlanner(
    const std::string& name, const planner::PlannerConfig& config, const std::string& delta_file,
    const std::string& delta_field, const std::string& name_file = "",
    const std::string& name_field = "--planner") {
  try {
    return planner::makePlanner(name, config);
  } catch (const std::invalid_argument&) {
    checkPlannerName(name, name_file, name_field);
    if (!config.delta_auto) throw;
    throw InputError(delta_file, delta_field, "auto",
                     "auto needs the planner " + planner::ropePlannerList() + ", not " + name);
  }
}

}  // namespace rope::sim
