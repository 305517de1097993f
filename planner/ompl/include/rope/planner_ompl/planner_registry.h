#pragma once
/// @file
/// The planner registry: every planner of rope::planner and rope::planner_ompl by its --planner
/// name, built from one PlannerConfig. The binaries (rope_plan, rope_fly, the benchmarks) choose
/// their planner through it. Part of rope::planner_ompl because it registers the OMPL peers
/// (ompl_peer.h) too.

#include "rope/planner/planner.h"
#include "rope/planner/rrt_rope_auto.h"

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace rope::planner {

/// Settings shared by every planner the registry builds.
struct PlannerConfig {
  double delta_m = 0.6;    ///< RRT-Rope delta (and the rope shortener's); unused with delta_auto
  std::uint64_t seed = 1;  ///< each planner's seed
  /// "delta: auto" (rrt_rope_auto.h): the RRT-Rope variants (ropePlannerList()) run at the delta
  /// of delta_model or, without one, at each of RrtRopeAutoOptions' default candidate deltas,
  /// keeping the best path; the planner is an
  /// RrtRopeAuto named "<name>-auto". Any other name with delta_auto is an error.
  bool delta_auto = false;
  double speed_mps = 2.0;  ///< with delta_auto: v of g_t = c / v + t, > 0
  /// With delta_auto: not empty, delta comes from this model (RrtRopeAutoOptions::model), one
  /// RRT-Rope query at the model's delta for the query's distance and speed_mps.
  DeltaModel delta_model{};
};

/// Every name makePlanner accepts: "rrt-rope" (default: RrtRopeOptions::standard, the rope
/// pulled taut, then 3 restarts and the paper's Sec. VI continuation when the first rope could
/// escape its corridor), "rrt-rope-fast" (the rope alone: RrtRopeOptions::fast),
/// "rrt-rope-paper" (Algorithms 1-2 as published), "rrt-rope-informed" (the fast rope, then the
/// continuation), "rrt-rope-escape" (3 restarts, the continuation and taut corners, always),
/// "rrt-rope-eps" (classic epsilon search, then the fast rope), "rrt-connect" (our search without epsilon, no shortening),
/// "rrt-connect-eps" (classic, no shortening); the baselines of rope::planner, all with
/// epsilon_m = delta_m: "rrt" (rrt.h), "rrt-star", "informed-rrt-star",
/// "informed-rrt-star-noeps" (rrt_star.h), "a-star" (a_star.h, default 0.2 m lattice),
/// "rrt-connect-partial-shortcut", "rrt-connect-node-pruning", "rrt-connect-elastic-strips"
/// (path_shorteners.h: our search without epsilon, then that shortener); and the OMPL peers.
/// Aliases (canonicalPlannerName) are accepted too and not listed.
[[nodiscard]] std::vector<std::string> plannerNames();
/// The registry's name for `name`: the name itself, or the planner an alias stands for. A suffix
/// "-eps" turns the epsilon step of the search on and "-noeps" off, whichever is the planner's
/// own default, so both spellings are accepted: "rrt-rope-fast-eps" (= "rrt-rope-eps"),
/// "rrt-connect-noeps" (= "rrt-connect"), "informed-rrt-star-eps" (= "informed-rrt-star"),
/// "rrt-star-eps" (= "rrt-star"), "rrt-eps" (= "rrt").
[[nodiscard]] std::string canonicalPlannerName(const std::string& name);
/// The RRT-Rope variants, the names delta_auto can wrap, as a list for messages:
/// "rrt-rope, rrt-rope-paper, ... or rrt-rope-eps".
[[nodiscard]] std::string ropePlannerList();
/// True for the anytime planners, which run until their termination condition and so should be
/// given a time budget rather than a deadline: "ompl-informedrrtstar", "ompl-bitstar",
/// "rrt-star", "informed-rrt-star", "informed-rrt-star-noeps".
[[nodiscard]] bool isAnytimePlanner(const std::string& name);
/// Builds a planner by name. @throws std::invalid_argument on an unknown name or bad config
/// (delta_auto with a planner other than the RRT-Rope variants).
[[nodiscard]] std::unique_ptr<Planner> makePlanner(const std::string& name,
                                                   const PlannerConfig& config);

}  // namespace rope::planner
