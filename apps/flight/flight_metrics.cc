#include "flight_metrics.h"

#include "delta_json.h"
#include "fault_flags.h"
#include "fly_format.h"
#include "fly_outputs.h"
#include "mesh_credit.h"

#include "rope/sim/flight/explorer.h"

#include <octomap/OcTree.h>

#include <cmath>
#include <filesystem>
#include <optional>

namespace rope::sim {
namespace {

using fly::firstPlan;
using fly::plannedDelta_m;

// [x, y, z] of `p`, or null without one.
nlohmann::json pointOrNull(const std::optional<Eigen::Vector3d>& p) {
  return p ? nlohmann::json::array({p->x(), p->y(), p->z()}) : nlohmann::json(nullptr);
}

// How the mission ended: success, contacts, clearance, time out of the region.
void addOutcome(nlohmann::json& j, const FlightReport& r) {
  j["success"] = r.success;
  j["failure"] = r.failure;
  j["exit_code"] = r.exit_code;
  j["collisions"] = r.collisions;
  j["min_clearance_m"] = std::isfinite(r.min_clearance_m) ? r.min_clearance_m : -1.0;
  j["min_clearance_at"] = {r.min_clearance_at.x(), r.min_clearance_at.y(), r.min_clearance_at.z()};
  j["left_region"] = r.left_region;
  j["left_region_at"] = pointOrNull(r.left_region_at);
  j["left_region_time_s"] =
      r.left_region > 0 ? nlohmann::json(r.left_region_time_s) : nlohmann::json(nullptr);
}

// The return plan's cost and times, the lengths and times flown.
void addPlanAndFlight(nlohmann::json& j, const FlightReport& r, const PlanAttempt* plan,
                      bool planned) {
  j["path_cost_m"] = planned ? plan->result.stats.cost_m : 0.0;
  j["path_cost_found_m"] = planned ? plan->result.stats.cost_found_m : 0.0;
  j["flown_length_m"] = r.return_length_m;
  j["explore_length_m"] = r.explore_length_m;
  j["flight_time_s"] = r.flight_time_s;
  j["explore_time_s"] = r.explore_time_s;
  j["wall_time_s"] = r.timing.wall_s;
  j["plan_find_s"] = plan ? plan->result.stats.find_s : 0.0;
  j["plan_shorten_s"] = plan ? plan->result.stats.shorten_s : 0.0;
  j["plan_status"] = plan ? planner::toString(plan->result.status) : "not planned";
  j["replans"] = r.replans;
  // A return abandoned in flight: braked along the path and hovering (a safe stop), and where.
  j["stopped"] = r.stopped;
  j["stopped_at"] =
      r.stopped ? nlohmann::json::array({r.stopped_at.x(), r.stopped_at.y(), r.stopped_at.z()})
                : nlohmann::json(nullptr);
  // Injected faults (FaultOptions): sweeps lost and phantom obstacles.
  j["sweeps_dropped"] = r.sweeps_dropped;
  j["phantoms"] = r.phantoms;
  j["margin_fallbacks"] = r.margin_fallbacks;
  j["start_escapes"] = r.start_escapes;
  // Queries asked again from a hover after a failed one (FlightOptions::max_plan_retries).
  j["plan_retries"] = r.plan_retries;
}

// The delta and g_t of the first plan.
void addDeltaAndGt(nlohmann::json& j, const FlyRun& run, const PlanAttempt* plan, bool planned) {
  // delta_m: the delta of the first plan; with `delta: auto` the one its search chose (null
  // when it found no path), delta_auto true and each plan's search under plans[].delta_search.
  const bool delta_auto = run.scenario.planner.delta_auto;
  const double first_delta_m = plannedDelta_m(run, plan);
  j["delta_m"] = first_delta_m > 0.0 ? nlohmann::json(first_delta_m) : nlohmann::json(nullptr);
  j["delta_auto"] = delta_auto;
  // With delta auto: the delta model file it used (null: the search at plan time).
  j["delta_model"] = delta_auto && !run.scenario.planner.delta_model_file.empty()
                         ? nlohmann::json(run.scenario.planner.delta_model_file)
                         : nlohmann::json(nullptr);
  // g_t = c / v + t (Petit & Lussier Desbiens, SMC 2021, eq. 7) of the first plan: c its cost,
  // v the speed the return is flown at (uav.max_speed_mps), t the wall-clock time of its
  // solve() (with delta auto, every candidate's run; the planning map's update is not in it).
  j["plan_solve_s"] = plan ? plan->solve_s : 0.0;
  j["g_t_speed_mps"] = run.scenario.uav.max_speed_mps;
  j["g_t_s"] = planned ? nlohmann::json(plan->result.stats.cost_m / run.scenario.uav.max_speed_mps +
                                        plan->solve_s)
                       : nlohmann::json(nullptr);
}

// plans[]: each plan's time, status, cost, solve time, margin and delta.
nlohmann::json plansJson(const FlyRun& run) {
  nlohmann::json plans = nlohmann::json::array();
  for (const PlanAttempt& a : run.report.plans) {
    const bool exact = a.result.status == planner::PlannerStatus::kExact;
    nlohmann::json p = {
        {"sim_time_s", a.sim_time_s},
        {"status", planner::toString(a.result.status)},
        {"cost_m", exact ? nlohmann::json(a.result.stats.cost_m) : nlohmann::json()},
        {"solve_s", a.solve_s},
        {"margin_m", a.margin_m}};
    const double d = plannedDelta_m(run, &a);
    p["delta_m"] = d > 0.0 ? nlohmann::json(d) : nlohmann::json(nullptr);
    if (a.delta_selection) p["delta_search"] = deltaSelectionJson(*a.delta_selection);
    plans.push_back(std::move(p));
  }
  return plans;
}

// The planner, the world and the UAV; the best-known cost and how far above it the plan is.
void addSetup(nlohmann::json& j, const FlyRun& run, const PlanAttempt* plan, bool planned) {
  j["planner"] = run.planner_name;
  j["world"] = std::filesystem::path(run.world_path).stem().string();
  j["world_file"] = run.scenario.file;
  if (const std::string credit = meshCredit(run.scenario.mesh); !credit.empty()) {
    j["mesh_credit"] = credit;
  }
  j["uav_radius_m"] = run.scenario.uav.radius_m;
  j["safety_margin_m"] = run.scenario.uav.safety_margin_m;
  if (run.scenario.best_known) {
    j["best_known_cost_m"] = run.scenario.best_known->cost_m;
    if (planned) {
      j["cost_above_best_known"] =
          plan->result.stats.cost_m / run.scenario.best_known->cost_m - 1.0;
    }
  }
}

// The map's volumes and size, and the wall time of each part of the mission.
void addMapAndTiming(nlohmann::json& j, const FlyRun& run) {
  const FlightReport& r = run.report;
  const octomap::OcTree& tree = run.flight.mapper().tree();
  const MapVolumes vol = mapVolumes(tree);
  j["map"] = {{"resolution_m", tree.getResolution()},
              {"occupied_m3", vol.occupied_m3},
              {"free_m3", vol.free_m3},
              {"free_outside_region_m3", freeOutsideRegion_m3(tree, run.world)},
              {"leaves", tree.getNumLeafNodes()},
              {"sweeps", r.sweeps},
              {"rays", r.rays}};
  j["timing_s"] = {{"lidar", r.timing.lidar_s},
                   {"mapping", r.timing.mapping_s},
                   {"planning_map", r.timing.planning_map_s},
                   {"planning", r.timing.planning_s},
                   {"truth", r.timing.truth_s},
                   {"mission", r.timing.wall_s}};
  j["real_time_factor"] = r.timing.wall_s > 0.0 ? r.flight_time_s / r.timing.wall_s : 0.0;
}

}  // namespace

nlohmann::json flightMetrics(const FlyRun& run) {
  const FlightReport& r = run.report;
  const PlanAttempt* plan = firstPlan(r);
  const bool planned = plan != nullptr && plan->result.status == planner::PlannerStatus::kExact;
  nlohmann::json j;
  addOutcome(j, r);
  addPlanAndFlight(j, r, plan, planned);
  // The faults it was flown with (--fault), every field, injected or not.
  j["faults"] = faultsJson(run.faults);
  j["seed"] = run.scenario.planner.seed;
  addDeltaAndGt(j, run, plan, planned);
  j["plans"] = plansJson(run);
  addSetup(j, run, plan, planned);
  if (plan) {
    const auto& s = plan->result.stats;
    j["plan"] = {{"nodes_a", s.nodes_a},
                 {"nodes_b", s.nodes_b},
                 {"waypoints", s.waypoints},
                 {"waypoints_found", s.waypoints_found},
                 {"segment_checks", s.segment_checks},
                 {"point_checks", s.point_checks},
                 {"samples", s.samples}};
  }
  addMapAndTiming(j, run);
  return j;
}

}  // namespace rope::sim
