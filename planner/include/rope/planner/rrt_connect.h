#pragma once
/// @file
/// Path finding of RRT-Rope (Algorithm 1, line 1): RRT-Connect (Kuffner & LaValle 2000) with
/// or without the step epsilon, with intermediate nodes every delta on every branch (eq. 2).

#include "rope/planner/collision_checker.h"
#include "rope/planner/plan_result.h"
#include "rope/planner/rng.h"
#include "rope/planner/termination.h"
#include "rope/planner/tree.h"

#include <cstdint>

namespace rope::planner {

/// The two trees of a bidirectional search and where they met.
struct Forest {
  Forest(const Vec3& start, const Vec3& goal) : a(TreeId::kA, start), b(TreeId::kB, goal) {}
  Tree a;                       ///< grows from the start q_I
  Tree b;                       ///< grows from the goal q_G
  std::int32_t connect_a = -1;  ///< q_connect in A (-1 until connected)
  std::int32_t connect_b = -1;  ///< the node of B at the same position as connect_a
};

/// Options of the search.
struct RrtConnectOptions {
  double delta_m = 0.6;      ///< spacing of intermediate nodes on each branch (delta), > 0
  bool use_epsilon = false;  ///< classic RRT-Connect: extend by at most epsilon_m per step
  double epsilon_m = 0.6;    ///< the classic step, > 0 (used only when use_epsilon)
  /// Cap on the nodes of each tree, in [2, Tree::kMaxNodes]. A node costs about 100 bytes
  /// (the node, its k-d tree entry, its share of a path), so the default caps the two trees
  /// near 200 MB. A delta that is tiny next to the world (1e-4 m over a 200 m stope gives two
  /// million nodes a branch) meets it and the search stops cleanly (kTimeout,
  /// PlannerStats::node_limit_reached) instead of exhausting memory.
  std::uint64_t max_tree_nodes = 1'000'000;
  /// @throws std::invalid_argument naming the field and value when a length is not positive
  /// and finite, or max_tree_nodes is out of range.
  void validate() const;
};

/// Grows `forest` until the trees connect, `termination` fires (checked once per iteration and
/// polled in the per-delta branch checks, node insertions and k-d tree insertions), or a
/// branch would take a tree past options.max_tree_nodes (the piece count is range-checked
/// before any conversion; stats.node_limit_reached is then set).
///
/// Without epsilon, an iteration draws a free uniform sample q; the extending tree (A and B
/// alternate) wires q itself to its nearest node when that segment is free, and the other tree
/// then tries a straight connection from its nearest node to q. With epsilon, the extending
/// tree steps at most epsilon towards q and the other tree connects by repeated epsilon steps.
/// Every new branch gets intermediate nodes every delta_m at most.
/// @pre both roots are free (see checkEndpoints).
/// @return kExact once connected (forest.connect_a/connect_b set), else kTimeout (the trees may
///         then end in a partly added branch).
[[nodiscard]] PlannerStatus growRrtConnect(const CollisionChecker& checker,
                                           const RrtConnectOptions& options,
                                           const TerminationCondition& termination, SplitMix64& rng,
                                           Forest& forest, PlannerStats& stats);

/// The raw path tau_raw of Algorithm 1, lines 2-3: root of A to connect_a, then connect_b's
/// parent down to the root of B (connect_b is at connect_a's position and is not repeated).
[[nodiscard]] std::vector<Vec3> rawPath(const Forest& forest);

}  // namespace rope::planner
