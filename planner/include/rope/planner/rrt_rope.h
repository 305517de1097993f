#pragma once
/// @file
/// RRT-Rope (Petit & Lussier Desbiens, SMC 2021, Algorithm 1): RRT-Connect without epsilon and
/// with intermediate nodes every delta, then rope shortening on the two trees, then an exact
/// certification of every returned segment.

#include "rope/planner/planner.h"
#include "rope/planner/rope_shortener.h"
#include "rope/planner/rrt_connect.h"

#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace rope::planner {

/// Options of RRT-Rope. delta_m is used both by the search and by the shortener.
/// RrtRopeOptions{} is the fast preset (planner `rrt-rope-fast`: the rope alone); the default
/// planner `rrt-rope` is standard() (the rope pulled taut, then an escape from its corridor when
/// one can pay); paper() is Algorithms 1-2 as published.
struct RrtRopeOptions {
  double delta_m = 0.6;       ///< delta: intermediate-node spacing, > 0
  std::uint64_t seed = 1;     ///< seed of the planner's own engine
  bool use_epsilon = false;   ///< classic epsilon steps in the search (a baseline)
  double epsilon_m = 0.6;     ///< the classic step
  bool shorten = true;        ///< false: return the first path found (plain RRT-Connect)
  bool certify = true;        ///< re-check every returned segment (certify.h)
  ShortenOptions shortening;  ///< its delta_m is overwritten by delta_m
  /// Cap on each search tree's nodes (RrtConnectOptions::max_tree_nodes); the shortening's
  /// own cap is shortening.max_new_nodes.
  std::uint64_t max_tree_nodes = 1'000'000;
  /// More independent searches after the first, each from its own seed and each rope-shortened
  /// and certified, the shortest kept (escape from a poor corridor); 0: one search.
  std::uint32_t restarts = 0;
  /// After the rope (and the restarts), continue with Informed RRT* from the rope's trees, the
  /// paper's Section VI proposal (see RrtRope); off by default.
  bool informed_continuation = false;
  /// Restarts and the informed continuation run only when the first rope's path wraps an
  /// obstacle whose far side is near enough to pay (see RrtRope, Escape from local minima).
  bool escape_when_promising = false;
  std::uint64_t continuation_patience = 3000;  ///< iterations without a new best, >= 1
  double continuation_min_gain = 1e-3;         ///< relative gain of a new best, in [0, 1)
  double continuation_join_slack = 0.05;       ///< share above the best cost a join may be, [0, 10]
  std::uint64_t continuation_join_interval = 20;  ///< iterations between two joins tried
  /// @throws std::invalid_argument naming the field and value.
  void validate() const;

  /// RRT-Rope as published (planner `rrt-rope-paper`): the default search, shortening by
  /// ShortenOptions::paperExact(delta_m), no restarts, certified.
  [[nodiscard]] static RrtRopeOptions paper(double delta_m = 0.6, std::uint64_t seed = 1);
  /// The rope alone (planner `rrt-rope-fast`): RrtRopeOptions{} at delta_m and seed.
  [[nodiscard]] static RrtRopeOptions fast(double delta_m = 0.6, std::uint64_t seed = 1);
  /// The default planner `rrt-rope`: fast() with the taut step (shortening.taut_corners) and,
  /// when escapeCanPay says another corridor could be shorter (escape_when_promising), 3
  /// restarts and the informed continuation.
  [[nodiscard]] static RrtRopeOptions standard(double delta_m = 0.6, std::uint64_t seed = 1);
};

/// The RRT-Rope planner. Stats: find_s covers the search, shorten_s the shortening and the
/// certification; waypoints_found is m (eq. 3), waypoints m_rope (eq. 4).
///
/// @par Escape from local minima
/// A rope settles in the homotopy class (the corridor) of its first path, and no shortcut
/// changes classes. With `restarts`, independent searches sample classes in proportion to how
/// easily RRT-Connect finds them, so the best of n + 1 misses the better class only when every
/// search does. The order is anytime: the first rope, certified; then the taut step
/// (shortening.taut_corners) on it; then the restarts, each roped, a rope shorter than the
/// best rope so far pulled taut and kept when shorter than the best path; then the informed
/// continuation, and the taut step again on what it kept. Each new best is certified and
/// recorded in stats.cost_over_time, so a deadline that fires returns the best so far (every
/// restart shares the termination condition; its iteration count runs on across searches).
/// With escape_when_promising, the restarts and the continuation run only when the taut first
/// path wraps an obstacle whose far side could pay: for some run of up to four of its corners,
/// free space across the obstacle within the distance from the chord at which a corner could
/// still make the run shorter (a test of point lookups; a rope held by walls or by obstacles
/// wider than any gain says no, and the solve ends with the taut path).
/// With `informed_continuation` (Petit & Lussier Desbiens, SMC 2021, Sec. VI; Gammell et al.,
/// IROS 2014), the rope's start tree becomes RRT*'s, the rope's cost bounding the informed set.
/// An iteration draws a sample in the prolate hyperspheroid with foci start and goal and
/// transverse diameter the best cost, adds it under its cheapest free neighbour and rewires
/// (nodes that cannot beat the bound are not added), then tries to join it to the rope's goal
/// tree (the cheapest visible goal-tree node within the rewire radius). A joined path at most
/// continuation_join_slack above the best cost (one every continuation_join_interval
/// iterations at most) is rope-shortened and, when it beats the best by
/// continuation_min_gain, certified and kept. The slack lets a path through another corridor,
/// longer than the rope until its own rope pulls it taut, be tried. It stops when the
/// termination condition fires or after continuation_patience iterations without a new best.
///
/// The termination condition bounds every phase: the search (kTimeout), the shortening (cut short,
/// the path as it stands goes to certification) and the certification (a path is returned only
/// certified; once the condition has fired, the certification of a path found in time goes on
/// within certify.h's grace, and past it gives kTimeout). A node cap met in the search gives
/// kTimeout with stats.node_limit_reached; in the shortening, the path as it stands.
class RrtRope final : public Planner {
 public:
  /// @throws std::invalid_argument on bad options (e.g. delta_m <= 0).
  explicit RrtRope(RrtRopeOptions options, std::string name = "rrt-rope");
  [[nodiscard]] std::string name() const override { return name_; }
  [[nodiscard]] PlanResult solve(const CollisionChecker& checker, const Vec3& start,
                                 const Vec3& goal,
                                 const TerminationCondition& termination) override;

  /// The two trees of the last solve() after shortening (for renders and analysis); nullptr
  /// before the first solve() or when the endpoints were invalid.
  [[nodiscard]] const Forest* lastForest() const { return last_forest_.get(); }
  /// The first path found by the last solve() (tau_raw of Algorithm 1, lines 2-3); empty when
  /// the search found none.
  [[nodiscard]] const std::vector<Vec3>& lastRawPath() const { return last_raw_path_; }

 private:
  PlanResult solveWithRestarts(const CollisionChecker& checker, const Vec3& start, const Vec3& goal,
                               const TerminationCondition& termination);
  /// The informed continuation (informed_continuation) on last_forest_, from the certified
  /// `path` (its corridor's rope): replaces it with each certified new best and returns whether
  /// there was one; a best below record_below is recorded in stats.cost_over_time (and lowers it).
  bool continueInformed(const CollisionChecker& counted, const CollisionChecker& checker,
                        const Vec3& start, const Vec3& goal,
                        const TerminationCondition& termination,
                        std::chrono::steady_clock::time_point t0, std::vector<Vec3>& path,
                        double& record_below, PlannerStats& stats);
  RrtRopeOptions options_;
  std::string name_;
  SplitMix64 rng_;
  std::unique_ptr<Forest> last_forest_;
  std::vector<Vec3> last_raw_path_;
};

}  // namespace rope::planner
