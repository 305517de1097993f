#pragma once
/// @file
/// RRT* (Karaman & Frazzoli 2011) and Informed RRT* (Gammell, Srinivasa & Barfoot 2014), with or
/// without the step epsilon: the anytime baselines of the paper (Fig. 6).

#include "rope/planner/planner.h"
#include "rope/planner/rng.h"

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace rope::planner {

/// Options of RRT* / Informed RRT*.
struct RrtStarOptions {
  double epsilon_m = 0.6;  ///< maximum extension per step, > 0; also caps the rewire radius
  /// false: the sample itself becomes the new node when the segment from its nearest node is
  /// free (the paper's "Informed RRT* without epsilon"); the rewire radius is then not capped.
  bool use_epsilon = true;
  double goal_bias = 0.05;  ///< probability in [0, 1] that a sample is the goal itself
  /// > 0: a fixed rewire radius (metres); 0: the shrinking radius
  /// gamma_m * (log n / n)^(1/3), capped by epsilon_m when use_epsilon.
  double rewire_radius_m = 0.0;
  /// Constant of the shrinking radius, metres; 0: 1.1 * gamma*_RRT* of Karaman & Frazzoli
  /// (Theorem 38), 2 (1 + 1/3)^(1/3) (V / (4 pi / 3))^(1/3), with V the volume of the bounds,
  /// or, when informed and a path exists, of the informed set if smaller (Gammell et al. 2018).
  double gamma_m = 0.0;
  /// Informed sampling: once a path of cost c exists, samples are drawn uniformly in the prolate
  /// hyperspheroid with foci start and goal and transverse diameter c, intersected with the
  /// bounds.
  bool informed = false;
  std::uint64_t seed = 1;  ///< seed of the planner's own engine (re-seeded every solve)
  bool certify = true;     ///< re-check the returned path (certify.h)
  /// Return as soon as the first path is found and certified, instead of refining it until
  /// `termination` (the paper's Fig. 6 takes Informed RRT*'s path at the moment it is found).
  bool stop_at_first_path = false;
  /// Called with each newly certified best path and the seconds since solve() began (the time
  /// of its cost_over_time point), on the solving thread, before the search goes on: an anytime
  /// caller keeps the paths it wants (the paper's Fig. 6 ropes the path held at each budget).
  /// Its time counts against the termination condition. Empty: not called.
  std::function<void(double elapsed_s, const std::vector<Vec3>& path)> on_improved;
  /// @throws std::invalid_argument naming the field and value.
  void validate() const;
};

/// The asymptotically optimal RRT*, anytime: it runs until `termination` fires and returns the
/// best path found (kExact), or kTimeout when none was found.
///
/// An iteration draws a sample (goal with probability goal_bias; uniform in the bounds, or in
/// the informed set once a path exists), steers from its nearest node (at most epsilon_m when
/// use_epsilon), and, when that segment is free, adds the new node under the neighbour within
/// the rewire radius that gives it the lowest cost through a free segment, then rewires every
/// neighbour that the new node reaches more cheaply (costs propagate to the subtrees). The goal
/// joins the tree once a new node within the connection distance (epsilon_m, or the rewire
/// radius without epsilon) sees it; rewiring then keeps lowering its cost.
///
/// With certify, the best path is certified (certifyPathRepairing) each time its cost drops, so
/// that the answer at the deadline is the last certified path, with no work after the condition
/// fires (certification is polled like the search); kUncertified when a path was found but none
/// certified, kTimeout when the condition cut every certification short.
///
/// Stats: iterations, samples (every draw, rejected ones included), nodes_a, cost_found_m and
/// waypoints_found for the first path, cost_m and waypoints for the returned one, find_s for the
/// search and shorten_s for the certifications (together the budget, as for the OMPL anytime
/// peers).
///
/// @par External documentation
/// S. Karaman, E. Frazzoli, "Sampling-based algorithms for optimal motion planning", IJRR 30(7),
/// 2011. J. D. Gammell, S. S. Srinivasa, T. D. Barfoot, "Informed RRT*: optimal sampling-based
/// path planning focused via direct sampling of an admissible ellipsoidal heuristic", IROS 2014.
class RrtStar final : public Planner {
 public:
  /// @throws std::invalid_argument on bad options.
  explicit RrtStar(RrtStarOptions options, std::string name = "rrt-star");
  [[nodiscard]] std::string name() const override { return name_; }
  [[nodiscard]] PlanResult solve(const CollisionChecker& checker, const Vec3& start,
                                 const Vec3& goal,
                                 const TerminationCondition& termination) override;

 private:
  RrtStarOptions options_;
  std::string name_;
  SplitMix64 rng_;
};

/// A uniform sample of the prolate hyperspheroid with foci `a`, `b` and transverse diameter
/// `diameter_m` (>= |b - a|), drawn from `rng` (Gammell et al. 2014, Algorithm 2, in 3D).
[[nodiscard]] Vec3 sampleProlateHyperspheroid(const Vec3& a, const Vec3& b, double diameter_m,
                                              SplitMix64& rng);

}  // namespace rope::planner
