#pragma once
/// @file
/// Rope shortening of RRT-Rope (Algorithms 1-2, Petit & Lussier Desbiens, SMC 2021): on the two
/// trees of a bidirectional search, or on any given path.
///
/// @par What is kept from the paper
/// For each path node i, taken from the start, the nodes j are tried from the goal end back
/// towards i, farthest first. The first j whose segment (q_i, q_j) is free and whose shortcut
/// lowers the cost (betterPathCost, Algorithm 2) is taken: intermediate nodes are inserted on
/// (q_i, q_j) every delta at most, and the subpath between i and j is replaced by them. On the
/// trees, a shortcut inside A re-parents q_j onto the new chain hanging from q_i (lines 9-12);
/// inside B it re-parents q_i onto a chain hanging from q_j; from A to B the chain is added to B
/// from q_j and ends in a new B node at q_i, which becomes the connection node (lines 13-15).
/// Pairs whose subpath is already straight are skipped without a collision check.
///
/// @par Where this departs from the pseudo-code, and why
/// - Line 5 adds tau_raw[j] before j is defined; here the output is the path itself, so nothing
///   is added there.
/// - Algorithm 2 compares tree costs. Along the path, cost_A(q_j) - cost_A(q_i) (inside A),
///   cost_B(q_i) - cost_B(q_j) (inside B, whose costs run from the goal) and
///   tau_raw.cost - cost_A(q_i) - cost_B(q_j) (across) are all the length of the subpath from i
///   to j, so the three tests are the single test dist(q_i, q_j) < length(i..j) - min_gain_m.
///   The literal inside-B test of line 2 (dist + cost(q_i) < cost(q_j)) would compare costs
///   measured from different ends and is not used.
/// - Line 16 restarts from i = 0 after every shortcut, which costs O(m^2) checks per shortcut.
///   Here (unless options.restart_after_shortcut) the scan continues at i + 1 (as the paper's
///   text says), and whole passes are repeated (options.converge) in rounds: options.max_passes
///   passes in a row (1 by default), then corner refinement (below), and again while a round
///   gains more than options.convergence_ratio of the cost. Blocked pairs are remembered (node
///   positions never move), so a later pass re-checks only pairs with a new node.
/// - A published port of this shortener reads a stale index after erasing states and misses the
///   final shortcut into the goal; here indices are recomputed after each splice and j runs to
///   the last node.
/// - Before the exact check, a candidate is probed (options.probe_blocked) with isFree where it
///   passes the last exact refusals and the turning elements it cuts across, then at up to 15
///   points midpoint first, then near the ends of a long one: one blocked point proves it
///   blocked, for a few lookups instead of a clearance walk. The blocked ball of each refused
///   point (CollisionChecker::blockedBall) is kept as a witness (options.witnesses), and a
///   candidate passing within one is blocked without a lookup, as is the run of nearer
///   candidates from the same element that it hides. Both only prove truly blocked segments
///   blocked, so only speed changes. options.min_gain_ratio refuses chords that gain little for
///   their span (on a rope along a wall, chords between far-apart nodes gain millimetres).
/// - Optional corner refinement (options.refine_corners) runs after each series of passes: each
///   remaining corner k is cut by the chord between points of its two segments, the largest of the
///   fractions 1/2, 1/4, ... of the shorter neighbouring segment whose chord is free; repeated
///   until no corner improves by more than min_gain_m. Before cutting, a corner is slid along the
///   obstacle (options.slide_corners, when the checker offers clearance_m): moved down the
///   gradient of its two segments' length with the part pointing into the obstacle (along the
///   clearance gradient) removed, so that a rope held on an edge at the wrong height can slide
///   along it, which shortcuts between existing nodes cannot do. Rope passes then run again, and
///   so on until nothing improves. All of this only ever lowers the cost.
/// - Wrap shifts (options.shift_wraps_m), after the first pass (or after convergence, with
///   options.shift_when_converged): a rope pulled over a rounded edge settles where the first
///   path happened to cross it, and shortcuts between its nodes only tighten it there. Each run
///   of corners closer than options.wrap_gap_m is moved rigidly sideways (along the normal of
///   the plane of its two legs) by +-shift_wraps_m, then half of it (options.max_shift_trials
///   trials at most), re-shortened by rope passes between the far ends of its legs, and the
///   shift is kept when the result is shorter and every new piece is free.
/// - Taut corners (options.taut_corners), after the rounds: the path is reduced to its corners,
///   and in rounds each corner (and each pair joined by a leg shorter than both outer legs: the
///   two rims of a thin wall) moves to lower the length of its two legs along the best of a few
///   lines (the pull of the legs, each leg, the pull in the tangent plane of the nearest
///   obstacle, the obstacle's edge); along a line the length is convex, its minimum in closed
///   form, and the largest feasible step towards it is found by bisection. A corner keeps a
///   clearance above taut_clearance_m and both legs stay free by the exact isSegmentFree.
///   Straight corners go, corners that close on one edge merge, each round's displacement is
///   extrapolated (coordinate moves converge only linearly), and with taut_contacts a leg that
///   grazes an obstacle gets a corner there. The changed span is resampled every delta and
///   spliced in only when shorter and every piece is free and certified.
/// ShortenOptions::paperExact() turns every one of these departures off (planner
/// `rrt-rope-paper`).
/// With certify_pieces, the pieces a shortcut leaves are each certified by a clearance walk (a
/// checker's clearance is a lower bound that need not be continuous, so a piece of a segment
/// proven free as a whole is not always provable by itself), unless defer_piece_certification
/// leaves them to the certification of the returned path, which repairs what it cannot prove.
/// A caller of shortenPath who needs certified pieces certifies the result or turns it off.
/// Every accepted segment was checked with isSegmentFree, so the output is free whenever the
/// checker is exact or conservative; the cost never increases.

#include "rope/planner/collision_checker.h"
#include "rope/planner/rrt_connect.h"
#include "rope/planner/termination.h"

#include <cstdint>
#include <vector>

namespace rope::planner {

/// Options of the shortener. What each departure from the paper does is in the file comment;
/// what it buys is measured by the benchmarks (rope_bench_planner, docs/benchmarks.md).
struct ShortenOptions {
  /// Upper bound of max_new_nodes.
  static constexpr std::uint64_t kMaxNewNodes = 1'000'000'000;
  double delta_m = 0.6;  ///< spacing of intermediate nodes on new segments, > 0
  bool converge = true;  ///< repeat rounds of passes and refinement (see file comment)
  /// Rope passes in a row before each corner refinement, >= 1 (the cap on passes without it).
  std::uint32_t max_passes = 1;
  /// A shortcut, corner cut or shift must shorten the path by more than this, >= 0.
  double min_gain_m = 5e-3;
  /// A rope-pass shortcut must also gain more than this share of its subpath, in [0, 1).
  double min_gain_ratio = 0.0;
  /// Passes and rounds stop once one gains at most this share of the given path's cost, [0, 1).
  double convergence_ratio = 1e-3;
  /// The same for the rounds of corner refinement (local and cheap), in [0, 1).
  double refine_convergence_ratio = 1e-4;
  /// Cap on corner-refinement rounds between two series of rope passes, >= 1.
  std::uint32_t refine_rounds_per_pass = 4;
  bool refine_corners = true;  ///< corner cutting after each series of passes (file comment)
  /// In corner refinement, first slide the corner along the obstacle (needs clearance_m).
  bool slide_corners = false;
  std::uint32_t max_refine_rounds = 64;  ///< cap on rounds of passes and refinement
  /// Probe a segment with isFree before the exact check (file comment); only speed changes.
  bool probe_blocked = true;
  /// Blocked balls of refused probe points remembered as witnesses (file comment); 0: none.
  std::uint32_t witnesses = 8;
  /// Each piece a shortcut leaves must be certified on its own (certifySegmentByClearance).
  bool certify_pieces = true;
  /// With certify_pieces, leave the pieces of passes, cuts and shifts to the certification of
  /// the returned path (certifyPathRepairing, as RrtRope does); taut moves certify their own.
  bool defer_piece_certification = true;
  /// Lateral shift of each wrap, tried both ways and halved (file comment); 0 turns it off.
  double shift_wraps_m = 0.8;
  double wrap_gap_m = 1.0;             ///< corners closer than this along the path form one wrap
  std::uint32_t max_shift_trials = 2;  ///< cap on shift trials per wrap (0: none)
  /// Shift the wraps after full convergence (re-shortened with refinement) instead of after
  /// the first pass.
  bool shift_when_converged = false;
  /// After the rounds (with converge), pull the path's corners taut (file comment).
  bool taut_corners = false;
  /// With taut_corners: the taut step alone, no rope rounds before it (for a path that is a
  /// converged rope already, as RrtRope's kept paths are).
  bool taut_only = false;
  /// Once the taut corners converge, give each leg that grazes an obstacle a corner there.
  bool taut_contacts = true;
  std::uint32_t taut_max_rounds = 200;   ///< cap on taut rounds (>= 1)
  double taut_convergence_ratio = 1e-4;  ///< stop once a round gains at most this share, [0, 1)
  double taut_min_move_gain_m = 1e-7;    ///< a move must gain more than this (>= 0)
  double taut_clearance_m = 1e-4;        ///< a moved corner keeps this clearance (> 0)
  int taut_halvings = 4;                 ///< bisection steps towards the line minimum (>= 1)
  /// Algorithm 1, line 16: restart the scan at i = 0 after every shortcut (file comment).
  bool restart_after_shortcut = false;
  /// Cap on the nodes one shortening may insert, in [1, kMaxNewNodes]; reaching it stops the
  /// shortening with the path as it stands (ShortenStats::node_limit_reached).
  std::uint64_t max_new_nodes = 1'000'000;
  /// @throws std::invalid_argument naming the field and value on a bad value.
  void validate() const;

  /// Algorithms 1-2 as published (planner `rrt-rope-paper`): every departure listed in the file
  /// comment off. For each i from the start, j runs from the goal end back to i + 2; the first
  /// j whose subpath is not straight and whose segment is free, with dist(q_i, q_j) strictly
  /// below the subpath's length (no minimum gain: min_gain_m = 0), is shortcut with
  /// intermediate nodes every delta at most, and the scan restarts at i = 0
  /// (restart_after_shortcut); it ends when a whole scan finds no shortcut. No repeated passes
  /// (converge off), no corner refinement, no wrap shifts, no taut corners. Kept, because they
  /// change no result on an exact checker: the blocked-segment probe and the blocked-pair
  /// memory (speed), and certify_pieces (each piece of a shortcut certifiable by itself).
  /// "Straight" is the paper's bypass of pairs already joined by a straight line, read with a
  /// rounding margin: a subpath is straight when its length exceeds dist(q_i, q_j) by at most
  /// 1e-9 of itself (without it, a chain of collinear nodes would be re-cut for ever on
  /// rounding noise). `delta_m` is the given one.
  [[nodiscard]] static ShortenOptions paperExact(double delta_m = 0.6);
};

/// Counters of one shortening.
struct ShortenStats {
  std::uint64_t segment_checks = 0;        ///< isSegmentFree calls
  std::uint64_t probe_points = 0;          ///< isFree calls of the blocked-segment probe
  std::uint64_t witness_hits = 0;          ///< segments proven blocked by a remembered witness
  std::uint64_t piece_certifications = 0;  ///< clearance walks over pieces of shortcuts
  std::uint64_t cached_blocked_hits = 0;   ///< blocked pairs answered from memory
  std::uint64_t shortcuts = 0;             ///< shortcuts applied
  std::uint64_t passes = 0;                ///< passes over the path
  std::uint64_t wrap_shifts = 0;           ///< lateral wrap shifts kept
  std::uint64_t taut_splices = 0;          ///< taut-corner results spliced in
  std::vector<double> cost_after_pass_m;   ///< cost after each pass, then after refinement
  bool stopped = false;                    ///< the termination condition cut the shortening short
  bool node_limit_reached = false;         ///< max_new_nodes cut it short
};

/// Shortens the path of `forest` (Algorithm 1, lines 2-18) and rewires the trees as it goes;
/// tree costs are recomputed at the end. @pre forest is connected (growRrtConnect returned
/// kExact). @throws std::invalid_argument on bad options.
[[nodiscard]] std::vector<Vec3> shortenTrees(const CollisionChecker& checker, Forest& forest,
                                             const ShortenOptions& options,
                                             ShortenStats* stats = nullptr);

/// The same, honouring `termination` in every phase (passes, corner refinement and sliding,
/// wrap shifts, the clearance walks of new pieces), evaluated at iteration 0 and polled every
/// few units of work: when it fires the shortening returns the path as it stands (free, every
/// accepted piece checked; ShortenStats::stopped set) and the trees' costs are recomputed.
[[nodiscard]] std::vector<Vec3> shortenTrees(const CollisionChecker& checker, Forest& forest,
                                             const ShortenOptions& options,
                                             const TerminationCondition& termination,
                                             ShortenStats* stats = nullptr);

/// The path-only form: shortens any path (from A*, OMPL, ...) with the same rules.
/// @pre every segment of `path` is free. @throws std::invalid_argument on bad options.
[[nodiscard]] std::vector<Vec3> shortenPath(const CollisionChecker& checker,
                                            const std::vector<Vec3>& path,
                                            const ShortenOptions& options,
                                            ShortenStats* stats = nullptr);

/// The path-only form honouring `termination` as shortenTrees does.
[[nodiscard]] std::vector<Vec3> shortenPath(const CollisionChecker& checker,
                                            const std::vector<Vec3>& path,
                                            const ShortenOptions& options,
                                            const TerminationCondition& termination,
                                            ShortenStats* stats = nullptr);

}  // namespace rope::planner
