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
  std::uint64_t continuation_patience = 3000;  ///< iterations without a new best, >= 1
  double continuation_min_gain = 1e-3;         ///< relative gain of a new best, in [0, 1)
  double continuation_join_slack = 0.05;       ///< share above the best cost a join may be, [0, 10]
  std::uint64_t continuation_join_interval = 20;  ///< iterations between two joins tried
  /// @throws std::invalid_argument naming the field and value.
  void validate() const;

  /// RRT-Rope as published (planner `rrt-rope-paper`): the default search, shortening by
  /// ShortenOptions::paperExact(delta_m), no restarts, certified.
  [[nodiscard]] static RrtRopeOptions paper(double delta_m = 0.6, std::uint64_t seed = 1);
};

/// The RRT-Rope planner. Stats: find_s covers the search, shorten_s the shortening and the
/// certification; waypoints_found is m (eq. 3), waypoints m_rope (eq. 4).
///
/// @par Escape from local minima
/// A rope settles in the homotopy class (the corridor) of its first path, and no shortcut
/// changes classes. With `restarts`, independent searches sample classes in proportion to how
/// easily RRT-Connect finds them, so the best of n + 1 misses the better class only when every
/// search does; the taut step (shortening.taut_corners) then runs once, on the kept path (after
/// the informed continuation, when that is on). Every restart shares the termination condition
/// (its iteration count runs on across searches): when it fires, the best certified path so
/// far is returned.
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
  /// With informed_continuation and shortening.taut_corners: the taut step, once, on the path
  /// the continuation kept (the joins are shortened without it); kept when shorter and certified.
  void tautAfterContinuation(const CollisionChecker& counted, const CollisionChecker& checker,
                             const TerminationCondition& termination,
                             std::chrono::steady_clock::time_point t0, PlanResult& result);
  /// The informed continuation (informed_continuation) on last_forest_, from the certified
  /// result.path; replaces it with each certified new best.
  void continueInformed(const CollisionChecker& counted, const CollisionChecker& checker,
                        const Vec3& start, const Vec3& goal,
                        const TerminationCondition& termination,
                        std::chrono::steady_clock::time_point t0, PlanResult& result);
  RrtRopeOptions options_;
  std::string name_;
  SplitMix64 rng_;
  std::unique_ptr<Forest> last_forest_;
  std::vector<Vec3> last_raw_path_;
};

}  // namespace rope::planner
