#pragma once
/// @file
/// The rope shortcut of RRT-Rope (Petit & Lussier Desbiens, SMC 2021, Algorithm 1 lines 2-18,
/// path-only form) on an OMPL path, usable after any OMPL planner: on any state space, with the
/// space's distance and interpolate and the SpaceInformation's checkMotion.
///
/// @par What it does
/// 1. Intermediate states every `delta` at most are inserted on every segment (a segment whose
///    pieces do not all pass checkMotion is kept whole).
/// 2. Rope passes: for each state i from the start, the states j are tried from the goal end
///    back towards i, farthest first; the first j whose motion (q_i, q_j) is valid and shorter
///    than the subpath i..j by more than `min_gain` replaces that subpath, with intermediate
///    states every `delta` on it. Pairs found blocked are remembered (states never move), so a
///    later pass re-checks only pairs with a new state. Passes repeat while one shortens the path
///    by more than `convergence_ratio` of its length.
/// 3. Corner refinement (`refine_corners`): each remaining corner k is cut by the chord between a
///    point of each of its two segments, at 1/2, 1/4, ... of the shorter one, the first whose
///    pieces are valid and which gains more than `min_gain`; then rope passes again, and so on
///    until nothing improves.
///
/// With OMPL's DiscreteMotionValidator (the default), its checks are reproduced state for state
/// without its per-call allocations, and a shortcut's pieces are checked together, each state
/// once, coarse to fine over the shortcut; with any other motion validator its checkMotion is
/// called, on the whole shortcut and then on each piece.
///
/// Every piece of the returned path (between consecutive states) passed checkMotion on its own,
/// so the path passes PathGeometric::check() whenever the input did; its length never grows.
/// The termination condition is checked before every motion check: at the deadline the path
/// shortened so far is kept (a valid path either way).

#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/geometric/PathGeometric.h>

#include <cstdint>

namespace rope::geometric {

/// Options of ropeShortcutPath. Lengths are in the state space's distance units.
struct RopeSimplifierOptions {
  /// Spacing of intermediate states; <= 0 picks defaultDelta(space).
  double delta = 0.0;
  /// A shortcut or corner cut must shorten the path by more than this; < 0 picks 1e-4 of the
  /// space's maximum extent.
  double min_gain = -1.0;
  /// Passes (and refinement rounds) stop once one gains at most this fraction of the path's
  /// length, in [0, 1).
  double convergence_ratio = 1e-3;
  bool refine_corners = true;  ///< cut the remaining corners (see file comment)
  /// Before the rope passes, one pass that tries only the path's corners as shortcut ends (the
  /// states between are intermediate states on straight runs): removes most detours of a raw
  /// path for a fraction of the motion checks.
  bool corner_pass = true;
  /// After the first round (rope passes to convergence, then corner refinement), the passes of
  /// later rounds try only the path's corners as shortcut ends: they join the corners that
  /// refinement moved, at a fraction of a full pass's checks (rope_bench_ompl
  /// --rope-full-passes turns this off; see planner/README.md for the figures).
  bool later_rounds_corners_only = true;
  std::uint32_t max_rounds = 32;  ///< cap on rounds of passes + refinement (>= 1)
  /// @throws std::invalid_argument naming the field and value on a NaN or out-of-range value.
  void validate() const;
};

/// Counters of one call.
struct RopeSimplifierStats {
  /// Motions checked (a shortcut and its pieces count once with OMPL's DiscreteMotionValidator).
  std::uint64_t motion_checks = 0;
  std::uint64_t shortcuts = 0;    ///< rope shortcuts applied
  std::uint64_t corner_cuts = 0;  ///< corners cut by refinement
  std::uint64_t passes = 0;       ///< rope passes run
  bool terminated = false;        ///< the termination condition fired before convergence
};

/// The default delta of a space: 5% of its maximum extent. (rope_bench_ompl, 31-201 runs: on
/// the 3-D box world 10% gave a 1% longer median path for about 8% less CPU time, on SE(3) a
/// 9% longer path for 1.5 times the CPU time; 2% gave no shorter path than 5% for about twice
/// the time.)
[[nodiscard]] double defaultDelta(const ompl::base::StateSpace& space);

/// Rope-shortens `path` in place (see file comment) until convergence or `ptc`.
/// @pre every motion of `path` is valid (PathGeometric::check()); `path.getSpaceInformation()`
///      is set up.
/// @return true when the path was shortened.
/// @throws std::invalid_argument on bad options.
bool ropeShortcutPath(ompl::geometric::PathGeometric& path,
                      const ompl::base::PlannerTerminationCondition& ptc,
                      const RopeSimplifierOptions& options = {},
                      RopeSimplifierStats* stats = nullptr);

/// The same without a deadline.
bool ropeShortcutPath(ompl::geometric::PathGeometric& path,
                      const RopeSimplifierOptions& options = {},
                      RopeSimplifierStats* stats = nullptr);

}  // namespace rope::geometric
