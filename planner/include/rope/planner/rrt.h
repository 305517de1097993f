#pragma once
/// @file
/// RRT (LaValle 1998), the paper's simplest baseline: one tree grown from the start by steps of
/// at most epsilon, with a goal bias.

#include "rope/planner/planner.h"
#include "rope/planner/rng.h"

#include <cstdint>
#include <string>

namespace rope::planner {

/// Options of RRT.
struct RrtOptions {
  double epsilon_m = 0.6;   ///< maximum extension per step, > 0
  double goal_bias = 0.05;  ///< probability in [0, 1] that a sample is the goal itself
  std::uint64_t seed = 1;   ///< seed of the planner's own engine (re-seeded every solve)
  bool certify = true;      ///< re-check the returned path (certify.h)
  /// @throws std::invalid_argument naming the field and value.
  void validate() const;
};

/// Rapidly-exploring random tree from the start.
///
/// Each iteration draws a sample (the goal with probability goal_bias, else uniform in the
/// bounds), steps at most epsilon_m from its nearest node towards it and adds the new node when
/// that segment is free. The search stops with a path as soon as a new node lies within
/// epsilon_m of the goal and the segment to the goal is free; the path is not shortened.
/// Stats: iterations, samples, nodes_a(_found), waypoints(_found), cost(_found)_m, find_s
/// (search), shorten_s (certification only), point_checks, segment_checks.
///
/// @par External documentation
/// S. M. LaValle, "Rapidly-exploring random trees: a new tool for path planning", TR 98-11,
/// Iowa State University, 1998.
class Rrt final : public Planner {
 public:
  /// @throws std::invalid_argument on bad options.
  explicit Rrt(RrtOptions options, std::string name = "rrt");
  [[nodiscard]] std::string name() const override { return name_; }
  [[nodiscard]] PlanResult solve(const CollisionChecker& checker, const Vec3& start,
                                 const Vec3& goal,
                                 const TerminationCondition& termination) override;

 private:
  RrtOptions options_;
  std::string name_;
  SplitMix64 rng_;
};

}  // namespace rope::planner
