#pragma once
/// @file
/// What a planner returns: a status, a path and its statistics.

#include "rope/planner/collision_checker.h"

#include <cstdint>
#include <string>
#include <vector>

namespace rope::planner {

/// Outcome of a planning query. Deliberately no conversion to bool: compare with kExact.
enum class [[nodiscard]] PlannerStatus{
    kExact,         ///< a certified path from start to goal was found
    kTimeout,       ///< the termination condition fired (or a node cap was met) before a
                    ///< certified path was found
    kInvalidStart,  ///< start not finite, outside the bounds, or blocked
    kInvalidGoal,   ///< goal not finite, outside the bounds, or blocked
    kUncertified,   ///< a path was found but a segment failed the exact re-check (see certify.h)
};

/// Lower-case name of a status ("exact", "timeout", "invalid_start", "invalid_goal",
/// "uncertified").
[[nodiscard]] const char* toString(PlannerStatus status);

/// Sum of the Euclidean lengths of consecutive waypoints, in metres.
[[nodiscard]] double pathCost_m(const std::vector<Vec3>& waypoints);

/// Counters of one planning query.
/// One point of a planner's best cost over time: the cost of the certified path it holds from
/// `t_s` seconds after its search began.
struct CostAtTime {
  double t_s = 0.0;
  double cost_m = 0.0;
};

struct PlannerStats {
  std::uint64_t iterations = 0;              ///< search iterations (one random sample each)
  std::uint64_t samples = 0;                 ///< random samples drawn
  std::uint64_t point_checks = 0;            ///< CollisionChecker::isFree calls
  std::uint64_t segment_checks = 0;          ///< CollisionChecker::isSegmentFree calls
  std::uint64_t shorten_segment_checks = 0;  ///< part of segment_checks spent shortening
  std::uint64_t nodes_a_found = 0;           ///< nodes of the start tree when the path was found
  std::uint64_t nodes_b_found = 0;           ///< nodes of the goal tree when the path was found
  std::uint64_t nodes_a = 0;                 ///< nodes of the start tree after shortening
  std::uint64_t nodes_b = 0;                 ///< nodes of the goal tree after shortening
  std::uint64_t waypoints_found = 0;         ///< m of eq. 3: waypoints of the first path found
  std::uint64_t waypoints = 0;               ///< m_rope of eq. 4: waypoints of the returned path
  std::uint64_t shortcuts = 0;               ///< shortcuts applied while shortening
  std::uint64_t shorten_passes = 0;          ///< passes of the shortener over the path
  double cost_found_m = 0.0;                 ///< c(tau_f): cost of the first path found
  double cost_m = 0.0;                       ///< cost of the returned path
  double find_s = 0.0;                       ///< wall-clock time to find the first path
  double shorten_s = 0.0;                    ///< wall-clock time to shorten it (and certify it)
  bool node_limit_reached = false;  ///< a node cap (max_tree_nodes, max_new_nodes) stopped it
  bool stopped_shortening = false;  ///< the termination condition cut the shortening short
  /// The condition fired before the path was certified, and certify.h's grace certified it.
  bool certified_after_stop = false;
  /// Units of work the certification did after the condition fired (certify.h's grace, at most
  /// kCertifyGraceUnits; 0 when it finished in time), whether or not it certified the path.
  std::uint32_t certify_grace_units = 0;
  /// The best certified cost over time, one point per improvement (anytime planners; RRT-Rope
  /// with restarts: each kept restart and the taut step). Empty when not recorded.
  std::vector<CostAtTime> cost_over_time;
};

/// A planner's answer. `path` is empty unless status is kExact.
struct PlanResult {
  PlannerStatus status = PlannerStatus::kTimeout;
  std::vector<Vec3> path;
  PlannerStats stats;
};

}  // namespace rope::planner
