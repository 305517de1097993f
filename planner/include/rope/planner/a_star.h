#pragma once
/// @file
/// A* (Hart, Nilsson & Raphael 1968) on a 26-connected lattice over the checker's bounds: the
/// paper's grid baseline (Fig. 6).

#include "rope/planner/planner.h"

#include <cstdint>
#include <string>

namespace rope::planner {

/// Options of A*.
struct AStarOptions {
  double resolution_m = 0.2;  ///< lattice spacing, > 0
  /// Largest lattice (nodes) the planner agrees to build: memory is about 14 bytes a node.
  std::uint64_t max_cells = 20'000'000;
  /// When the lattice over the bounds at resolution_m holds more than max_cells nodes: false,
  /// solve() throws; true, the resolution is multiplied by 1.25 until the lattice fits (the
  /// spacing used is resolutionUsed_m()). The registry's "a-star" coarsens, so that it runs on
  /// any map.
  bool coarsen_to_fit = false;
  bool certify = true;  ///< re-check the returned path (certify.h)
  /// @throws std::invalid_argument naming the field and value.
  void validate() const;
};

/// A* over the lattice bounds.min_m + resolution_m * (i, j, k) inside the bounds.
///
/// A lattice node is usable when isFree; an edge to one of its 26 neighbours when
/// isSegmentFree. Both are checked lazily, once each. The start and the goal are attached to
/// their nearest usable lattice nodes whose segment to them is free (searched in growing cubes,
/// ties by lattice index). The heuristic is the Euclidean distance to the goal's lattice node
/// (consistent, so the path is optimal on the lattice); among equal f the node with the larger g,
/// then the lower index, is expanded first. Runs of collinear moves are merged into one
/// segment. Deterministic (no random numbers). One iteration is one node expansion; kTimeout
/// means the termination condition fired, or the lattice holds no path.
/// Stats: iterations (expansions), nodes_a (nodes reached), waypoints(_found), cost(_found)_m,
/// find_s, shorten_s (certification), point_checks, segment_checks.
///
/// @par External documentation
/// P. E. Hart, N. J. Nilsson, B. Raphael, "A formal basis for the heuristic determination of
/// minimum cost paths", IEEE Trans. SSC 4(2), 1968.
class AStar final : public Planner {
 public:
  /// @throws std::invalid_argument on bad options.
  explicit AStar(AStarOptions options, std::string name = "a-star");
  [[nodiscard]] std::string name() const override { return name_; }
  /// @throws std::invalid_argument naming max_cells when the lattice over the checker's bounds
  ///         has more than max_cells nodes (unless coarsen_to_fit).
  [[nodiscard]] PlanResult solve(const CollisionChecker& checker, const Vec3& start,
                                 const Vec3& goal,
                                 const TerminationCondition& termination) override;
  /// The lattice spacing of the last solve (resolution_m, or coarser with coarsen_to_fit); 0
  /// before the first solve.
  [[nodiscard]] double resolutionUsed_m() const { return resolution_used_m_; }

 private:
  AStarOptions options_;
  std::string name_;
  double resolution_used_m_ = 0.0;
};

}  // namespace rope::planner
