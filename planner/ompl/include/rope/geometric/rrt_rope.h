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
/// @par Phase 3: taut step (on by default; "taut")
/// The rope's corners are pulled taut: each moves to shorten its two legs, every new leg passing
/// checkMotion (whole, or piece by piece with states every delta), and the result is kept only
/// when shorter. On a plain 3-D RealVectorStateSpace this is the planner library's taut step
/// (rope::planner::ShortenOptions::taut_corners) on the space seen as its CollisionChecker:
/// corners move along their legs' pull and their legs and, when the validity checker reports an
/// exact or lower-bound clearance (StateValidityCheckerSpecs), along the nearest obstacle's
/// tangent plane and edge, keeping more than "taut_clearance". On any other space, with OMPL's
/// abstractions only (isValid, checkMotion, distance, interpolate): each corner moves towards the
/// chord between its neighbours and along each leg, the largest valid step of each line found by
/// bisection; a corner whose neighbours see each other goes.
///
/// @par Phase 4: escape ("restarts", default 3, and "escape_gate")
/// A rope stays in the corridor of its first path. With restarts > 0, more searches follow, each
/// on fresh trees from the same start and goal, rope-shortened, and pulled taut when its rope is
/// shorter than the best rope so far; the shortest path is kept. With escape_gate (the default)
/// they run only when the planner library's escape test (rope::planner::detail::escapeCanPay:
/// point lookups across the obstacle the taut path wraps) says the far side of an obstacle is
/// near enough for another corridor to be shorter. That test needs a plain 3-D RealVectorStateSpace;
/// on any other space, with the gate on, no restart runs. With the gate off the restarts always
/// run, on any space. taut 0 and restarts 0 give the former default: the rope alone.
///
/// @par Termination
/// The PlannerTerminationCondition is checked in every iteration of each search, before every
/// motion check of the shortening and of the taut step, and in the escape test's lookups. At the
/// deadline: once a path has been found, the best path so far is returned (EXACT_SOLUTION, it is
/// valid): the first rope shortened so far, or a shorter one of a later step; during the first
/// search, the start-tree path to the state nearest the goal is returned as APPROXIMATE_SOLUTION
/// (TIMEOUT when the tree is only the start). Every returned path passes PathGeometric::check().
/// The progress property "best cost" only goes down within a solve().
///
/// @par Nearest neighbours and motion checks
/// On a plain RealVectorStateSpace the trees are exact scans of contiguous coordinates (OMPL's
/// GNAT past 2,048 states); on any other space, OMPL's default structure for it. With OMPL's
/// DiscreteMotionValidator its checks are reproduced state for state without its per-call
/// allocations; any other motion validator is called (rope_simplifier.h).
///
/// @par Reproducibility
/// States are drawn by the space's sampler, seeded like every OMPL sampler from
/// ompl::RNG::setSeed (a restart draws on from the same sampler); the planner has no randomness
/// of its own and reads no clock.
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

/// What the steps after the first search did in the last solve().
struct RRTRopeSteps {
  double rope_cost = 0.0;     ///< length of the first rope (0 when no path was found)
  double taut_cost = 0.0;     ///< the same after the taut step (rope_cost when it gained nothing)
  bool taut_library = false;  ///< the taut step was the planner library's (plain R^3)
  bool escape_asked = false;  ///< the escape test was asked
  bool escape_pays = false;   ///< its answer (true too when the gate is off)
  unsigned searches = 0;      ///< searches that found a path (the first and each restart's)
};

/// RRT-Rope on OMPL's abstractions. Parameters (setParam / ompl_benchmark): "delta" (spacing of
/// intermediate states, space units; 0 picks defaultDelta), "shorten" (0/1),
/// "extend_to_obstacle" (0/1), "refine_corners" (0/1), "taut" (0/1), "taut_clearance" (space
/// units; 0 picks 1e-4 of the space's maximum extent), "restarts" (0 to 1000), "escape_gate"
/// (0/1); a value out of range is refused (setParam returns false, the setter throws).
/// Progress properties: "iterations INTEGER", "best cost REAL", "tree states INTEGER".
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
  /// Both trees of the last search (after restarts, the last restart's): start-tree vertices
  /// tagged 1, goal-tree vertices tagged 2, the roots marked as start and goal vertices; the
  /// connection as an edge between the trees.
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
  /// On (default): the taut step after the rope (Phase 3); applies only with shorten.
  void setTaut(bool taut) { taut_ = taut; }
  [[nodiscard]] bool getTaut() const { return taut_; }
  /// Clearance the taut step's corners keep on a plain 3-D RealVectorStateSpace whose validity
  /// checker reports a clearance (Phase 3), space units; 0 (default) picks 1e-4 of the space's
  /// maximum extent. @throws std::invalid_argument when negative or not finite.
  void setTautClearance(double clearance);
  [[nodiscard]] double getTautClearance() const { return taut_clearance_; }
  /// Searches after the first (Phase 4), default 3; applies only with shorten.
  /// @throws std::invalid_argument above 1000.
  void setRestarts(unsigned int restarts);
  [[nodiscard]] unsigned int getRestarts() const { return restarts_; }
  /// On (default): the restarts run only when the escape test says they can pay (Phase 4).
  void setEscapeGate(bool on) { escape_gate_ = on; }
  [[nodiscard]] bool getEscapeGate() const { return escape_gate_; }

  /// Counters of the last solve(): the iterations of every search, the first rope's shortening.
  [[nodiscard]] std::uint64_t iterations() const { return iterations_; }
  [[nodiscard]] const RopeSimplifierStats& lastSimplifierStats() const { return last_stats_; }
  /// Length of the first path found by the last solve() (before shortening); 0 if none.
  [[nodiscard]] double lastRawCost() const { return raw_cost_; }
  [[nodiscard]] const RRTRopeSteps& lastSteps() const { return steps_; }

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
  enum class Search { kConnected, kStopped, kNoGoal };
  // One search on the current trees (new roots from pis_): kConnected with the certified
  // connection in `found`, kStopped at the deadline, kNoGoal when no goal state was sampled.
  Search search(const ompl::base::PlannerTerminationCondition& ptc,
                std::vector<const Motion*>& found);
  // Frees both trees (a restart's fresh start; the start and goal states come again from pis_).
  void resetTrees();
  /// solve() without a connection by the deadline: the start-tree path to the state nearest the
  /// goal, as an approximate solution (TIMEOUT when there is none).
  ompl::base::PlannerStatus addApproximateSolution();
  // The path of the certified connection `found`, rope-shortened unless disabled.
  [[nodiscard]] std::shared_ptr<ompl::geometric::PathGeometric> ropeOf(
      const std::vector<const Motion*>& found, const ompl::base::PlannerTerminationCondition& ptc,
      RopeSimplifierStats* stats);
  // The taut step (Phase 3) on `path`, when on; true when it shortened the path.
  bool pullTaut(ompl::geometric::PathGeometric& path,
                const ompl::base::PlannerTerminationCondition& ptc);
  // Phase 4 after the first path `best` (taut), whose rope was rope_cost long: the restarts,
  // each better path replacing `best`.
  void escape(std::shared_ptr<ompl::geometric::PathGeometric>& best, double rope_cost,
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
  bool taut_ = true;
  double taut_clearance_ = 0.0;
  unsigned int restarts_ = 3;
  bool escape_gate_ = true;
  RRTRopeSteps steps_;
  bool symmetric_ = true;
  RopeSimplifierOptions options_;
  RopeSimplifierStats last_stats_;
  std::atomic<std::uint64_t> iterations_{0};  // read by progress properties from another thread
  std::atomic<double> best_cost_{0.0};
  std::atomic<std::size_t> tree_states_{0};
  double raw_cost_ = 0.0;
};

}  // namespace rope::geometric
