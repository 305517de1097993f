#pragma once
/// @file
/// RRT-Rope as an OMPL planner (Petit & Lussier Desbiens, SMC 2021, Algorithm 1), on any
/// SpaceInformation: OMPL 1.5 from Debian; only API common to OMPL 1.5, 1.6 and 1.7 is used.
///
/// @par Phase 1: search
/// RRT-Connect (Kuffner & LaValle 2000) without the step epsilon: each iteration samples a valid
/// state q from the space's sampler; the extending tree (start and goal trees alternate) wires q
/// to its nearest state when that motion is valid (or, with extend_to_obstacle, the default, the
/// valid part of that motion up to the first invalid state), with intermediate states every
/// `delta` on the branch (the space's interpolate), and the other tree then tries the same from
/// its nearest state to q; the trees are connected when both reach q. Every piece of the path found (between
/// consecutive states) is then checked with checkMotion on its own; should one fail (a branch
/// valid as a whole whose piece grazes an obstacle at the checking resolution), the subtree below
/// it is pruned and the search goes on. Roots are the problem definition's start states and states sampled
/// from its goal (a GoalSampleableRegion: GoalState, GoalStates, or any sampleable region), as
/// OMPL's RRTConnect does.
///
/// @par Phase 2: rope shortening
/// The path found is rope-shortened (rope_simplifier.h: farthest first, intermediate states every
/// delta, corner refinement) with the remaining time.
///
/// @par Termination
/// The PlannerTerminationCondition is checked in every iteration of the search and before every
/// motion check of the shortening. At the deadline: during the shortening, the path shortened so
/// far is returned (EXACT_SOLUTION, it is valid); during the search, the start-tree path to the
/// state nearest the goal is returned as APPROXIMATE_SOLUTION (TIMEOUT when the tree is only the
/// start). Every returned path passes PathGeometric::check().
///
/// @par Nearest neighbours and motion checks
/// On a plain RealVectorStateSpace the trees are exact scans of contiguous coordinates (OMPL's
/// GNAT past 2,048 states); on any other space, OMPL's default structure for it. With OMPL's
/// DiscreteMotionValidator its checks are reproduced state for state without its per-call
/// allocations; any other motion validator is called (rope_simplifier.h).
///
/// @par Reproducibility
/// States are drawn by the space's sampler, seeded like every OMPL sampler from
/// ompl::RNG::setSeed; the planner has no randomness of its own.
///
/// @par External documentation
/// L. Petit and A. Lussier Desbiens, "RRT-Rope: a deterministic shortening approach for fast
/// near-optimal path planning in large-scale uncluttered 3D environments", IEEE SMC 2021.

#include "rope/geometric/rope_simplifier.h"

#include <ompl/base/Planner.h>
#include <ompl/datastructures/NearestNeighbors.h>

#include <atomic>
#include <cstdint>
#include <memory>
#include <vector>

namespace rope::geometric {

namespace detail {
class MotionChecker;
}  // namespace detail

/// RRT-Rope on OMPL's abstractions. Parameters (setParam / ompl_benchmark): "delta" (spacing of
/// intermediate states, space units; 0 picks defaultDelta), "shorten" (0/1),
/// "extend_to_obstacle" (0/1), "refine_corners" (0/1). Progress properties: "iterations INTEGER", "best cost REAL", "tree states INTEGER".
class RRTRope : public ompl::base::Planner {
 public:
  explicit RRTRope(const ompl::base::SpaceInformationPtr& si);
  ~RRTRope() override;
  RRTRope(const RRTRope&) = delete;
  RRTRope& operator=(const RRTRope&) = delete;

  [[nodiscard]] ompl::base::PlannerStatus solve(
      const ompl::base::PlannerTerminationCondition& ptc) override;
  void clear() override;
  void setup() override;
  /// Both trees: start-tree vertices tagged 1, goal-tree vertices tagged 2, the roots marked as
  /// start and goal vertices; the connection as an edge between the trees.
  void getPlannerData(ompl::base::PlannerData& data) const override;

  /// Spacing of intermediate states (space units); 0 picks defaultDelta at setup().
  /// @throws std::invalid_argument when negative or not finite.
  void setDelta(double delta);
  [[nodiscard]] double getDelta() const { return delta_; }
  /// Off: return the first path found (RRT-Connect without epsilon, intermediate states).
  void setShorten(bool shorten) { shorten_ = shorten; }
  [[nodiscard]] bool getShorten() const { return shorten_; }
  /// Options of the shortening phase; their delta is overwritten by getDelta().
  /// @throws std::invalid_argument on bad options.
  void setSimplifierOptions(const RopeSimplifierOptions& options);
  [[nodiscard]] const RopeSimplifierOptions& getSimplifierOptions() const { return options_; }
  /// On (default): a branch blocked on the way to its target keeps its valid prefix (when longer
  /// than delta), as RRT-Connect's connect step does; off: a branch is added whole or not at
  /// all (the paper's search). Applies to spaces with symmetric distance and interpolation only
  /// (otherwise always off). On the box worlds of rope_bench_ompl it gave shorter median paths
  /// in less time, in 3-D and in SE(3).
  void setExtendToObstacle(bool on) { extend_to_obstacle_ = on; }
  [[nodiscard]] bool getExtendToObstacle() const { return extend_to_obstacle_; }
  void setRefineCorners(bool refine) { options_.refine_corners = refine; }
  [[nodiscard]] bool getRefineCorners() const { return options_.refine_corners; }

  /// Counters of the last solve().
  [[nodiscard]] std::uint64_t iterations() const { return iterations_; }
  [[nodiscard]] const RopeSimplifierStats& lastSimplifierStats() const { return last_stats_; }
  /// Length of the first path found by the last solve() (before shortening); 0 if none.
  [[nodiscard]] double lastRawCost() const { return raw_cost_; }

 private:
  struct Motion;
  using Tree = std::shared_ptr<ompl::NearestNeighbors<Motion*>>;

  void freeMemory();
  Motion* addRoot(Tree& tree, const ompl::base::State* state, bool start_tree);
  // Wires `target` to its nearest state in `tree` (pieces every delta); the new leaf, or nullptr.
  Motion* growTo(Tree& tree, const ompl::base::State* target,
                 const ompl::base::PlannerTerminationCondition& ptc);
  // Checks every piece of `path` with checkMotion; on a failing piece, prunes the subtree below
  // it and returns false. `stopped` when the termination condition fired.
  bool certifyConnection(const std::vector<const Motion*>& path,
                         const ompl::base::PlannerTerminationCondition& ptc, bool& stopped);
  // Removes `top` and every motion below it from their tree (they stay owned, marked pruned).
  void prune(const Motion* top);
  // Start root to goal root through the two leaves at the same state.
  [[nodiscard]] std::vector<const Motion*> connectedPath(const Motion* start_leaf,
                                                         const Motion* goal_leaf) const;
  /// solve() without a connection by the deadline: the start-tree path to the state nearest the
  /// goal, as an approximate solution (TIMEOUT when there is none).
  ompl::base::PlannerStatus addApproximateSolution();
  /// solve() with the certified connection `found`: the path, rope-shortened unless disabled.
  ompl::base::PlannerStatus addExactSolution(const std::vector<const Motion*>& found,
                                             const ompl::base::PlannerTerminationCondition& ptc);

  ompl::base::StateSamplerPtr sampler_;
  std::unique_ptr<detail::MotionChecker> checker_;  // made by solve()
  ompl::base::State* spare_ = nullptr;              // scratch end state of a branch's valid prefix
  Tree start_tree_;
  Tree goal_tree_;
  std::vector<Motion*> motions_;  // every motion of both trees, owned here
  std::pair<const Motion*, const Motion*> connection_{nullptr, nullptr};
  double delta_ = 0.0;
  double used_delta_ = 0.0;
  bool shorten_ = true;
  bool extend_to_obstacle_ = true;
  bool symmetric_ = true;
  RopeSimplifierOptions options_;
  RopeSimplifierStats last_stats_;
  std::atomic<std::uint64_t> iterations_{0};  // read by progress properties from another thread
  std::atomic<double> best_cost_{0.0};
  std::atomic<std::size_t> tree_states_{0};
  double raw_cost_ = 0.0;
};

}  // namespace rope::geometric
