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
///   gains more than options.convergence_ratio of the cost. Blocked pairs are remembered (node positions never move), so a later pass
///   re-checks only pairs with a new node. (Against passes to convergence in each round, one
///   pass per round gave, with a 3 mm minimum gain, a 0.02% longer median path in 15% less time
///   on the env2 map, and the same median in 22% less time on env1.)
/// - A published port of this shortener reads a stale index after erasing states and misses the
///   final shortcut into the goal; here indices are recomputed after each splice and j runs to
///   the last node.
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
///   options.shift_when_converged): a rope pulled over a rounded edge
///   settles where the first path happened to cross it, and shortcuts between its nodes only
///   tighten it there; on a stope's brow the crossing decides most of what separates one seed's
///   cost from another's. Each run of corners is moved rigidly sideways (along the normal of the
///   plane of its two legs), both ways, re-shortened by rope passes between the far ends of its
///   legs, and the shift is kept when the result is shorter and every new piece is free.
/// ShortenOptions::paperExact() turns every one of these departures off (planner
/// `rrt-rope-paper`; what each buys is measured in planner/README.md).
/// Every accepted segment was checked with isSegmentFree, so the output is free whenever the
/// checker is exact or conservative; the cost never increases.

#include "rope/planner/collision_checker.h"
#include "rope/planner/rrt_connect.h"
#include "rope/planner/termination.h"

#include <cstdint>
#include <vector>

namespace rope::planner {

/// Options of the shortener.
struct ShortenOptions {
  /// Upper bound of max_new_nodes.
  static constexpr std::uint64_t kMaxNewNodes = 1'000'000'000;
  double delta_m = 0.6;           ///< spacing of intermediate nodes on new segments, > 0
  bool converge = true;           ///< repeat rounds of passes and refinement (see file comment)
  /// Rope passes in a row before each corner refinement (>= 1); without refine_corners, the cap
  /// on passes until one gains no more than convergence_ratio.
  std::uint32_t max_passes = 1;
  /// A shortcut, corner cut or shift must shorten the path by more than this (>= 0). 5 mm: on the
  /// env2 map, 1e-9 m gave a 0.09% shorter median path (27.360 against 27.384 m) for 2.7 times
  /// the time (micro-cuts multiply the corners that later passes re-check).
  double min_gain_m = 5e-3;
  /// A rope-pass shortcut must also shorten its subpath by more than this share of the
  /// subpath's length, in [0, 1) (it matters where the subpath is longer than min_gain_m /
  /// min_gain_ratio). On a long rope lying along a wall, the chords between its far-apart nodes
  /// gain millimetres and are refused by the exact check after a walk along the wall. Off by
  /// default: since the shortening probes where the last exact checks refused (see
  /// probe_blocked), such chords are cheap, and on stope-depth-200 (delta 0.3, 50 seeds) 3e-4
  /// lowered the median total time from 1.81 to 1.61 ms at the same median cost, while at
  /// delta 1 it lengthened 76 of 100 stope-depth-120 paths (by 3 mm on average). 0 in
  /// paperExact().
  double min_gain_ratio = 0.0;
  /// Passes (and refinement rounds) stop once one gains at most this fraction of the cost of the
  /// path given to the shortener, in [0, 1).
  double convergence_ratio = 1e-3;
  /// The same for the rounds of corner refinement, which are local and cheap, in [0, 1).
  double refine_convergence_ratio = 1e-4;
  /// Cap on corner-refinement rounds between two series of rope passes (>= 1).
  std::uint32_t refine_rounds_per_pass = 4;
  bool refine_corners = true;     ///< final corner cutting (see file comment)
  /// In corner refinement, first try sliding the corner along the obstacle (needs clearance_m).
  /// Off by default: on the env2 map it cost time and did not lower the median cost.
  bool slide_corners = false;
  std::uint32_t max_refine_rounds = 64;  ///< cap on corner-refinement rounds
  /// Before the exact isSegmentFree, probe points of the segment with isFree (where it passes
  /// the last exact refusals and the turning elements it cuts across, then up to 15 points
  /// midpoint first, then near the ends of a long one): a point that isFree refuses makes the
  /// segment blocked (as a node there would be), for a few lookups instead of a clearance walk.
  /// On a checker whose isFree and isSegmentFree agree, only speed changes.
  bool probe_blocked = true;
  /// With probe_blocked: the blocked ball of a blocked probe point (CollisionChecker::blockedBall,
  /// when its radius is positive) is remembered, the last `witnesses` of them, and a candidate
  /// segment that passes within a witness's radius is blocked without a lookup (as is, in a
  /// pass, the run of nearer candidates from the same element that the same witness hides).
  /// Such a segment is truly blocked, so the exact checks would refuse it too: only speed
  /// changes. 0 turns it off.
  std::uint32_t witnesses = 8;
  /// Take a shortcut only if each piece it leaves (between consecutive intermediate nodes) is
  /// also certified on its own by certifySegmentByClearance (when the checker offers a
  /// clearance). A checker's clearance is a lower bound that need not be continuous, so a piece
  /// of a segment proven free as a whole is not always provable by itself; this keeps the
  /// returned path certifiable segment by segment. Costs a short walk per piece of each
  /// accepted shortcut, unless defer_piece_certification leaves the walks to the certification
  /// of the returned path.
  bool certify_pieces = true;
  /// With certify_pieces: the rope passes' shortcuts, the corner cuts and the wrap shifts leave
  /// their pieces to the certification of the returned path (RrtRope's `certify`:
  /// certifyFoundPath walks every piece of the path once and repairs what it cannot prove by
  /// dropping waypoints) instead of walking each piece when it is made. Most pieces a pass
  /// makes are cut away again by its next shortcuts: on the env2 map the walks were a fifth of
  /// the passes' time, and on env1, env2, env3 and stope-depth-60 (200 seeds each, delta 0.6)
  /// not one walk of a shortcut's pieces failed. Taut moves still certify theirs. Off in
  /// paperExact(), whose result certifies piece by piece by itself; a caller of shortenPath who
  /// needs certified pieces certifies the result (certifyPathRepairing, as RrtRope and the
  /// ompl-rrtconnect-rope peer do) or turns it off.
  bool defer_piece_certification = true;
  /// After the first pass (with converge), each wrap (a run of corners whose gaps are below
  /// wrap_gap_m) is moved rigidly by +shift_wraps_m and -shift_wraps_m (then half of it, ... up
  /// to max_shift_trials trials) along the normal of the plane of its two legs, re-shortened by
  /// rope passes between the legs' far ends, and kept when shorter (see file comment). 0 turns
  /// it off.
  double shift_wraps_m = 0.8;
  double wrap_gap_m = 1.0;             ///< corners closer than this along the path form one wrap
  std::uint32_t max_shift_trials = 2;  ///< cap on shift trials per wrap (0: none)
  /// Shift the wraps after full convergence instead, each trial re-shortened with corner
  /// refinement too: on the env2 map the median cost drops further (about 0.1%) but the
  /// shortening takes about twice as long, so it is off by default.
  bool shift_when_converged = false;
  /// Taut corners (issue #13, item 2), after the rounds of passes and refinement (with
  /// converge): the path is reduced to its corners, and in rounds each corner (and each pair
  /// joined by a leg shorter than both outer legs: the two rims of a thin wall, which hold each
  /// other) moves to lower the length of its two legs along the best of a few lines: the pull
  /// of the legs; each leg (the corner slides along it); the pull in the tangent plane of the
  /// nearest obstacle (normal: the clearance gradient); and the obstacle's edge, whose
  /// direction is where the clearance gradient turns as the corner moves round it (the cross
  /// product of the gradients). Along a line the length is convex and its minimum is in closed
  /// form; when that point is not feasible, the largest feasible step towards it is found by
  /// bisection (taut_halvings steps). Feasible: the corner keeps a clearance above
  /// taut_clearance_m and both legs are free by the exact isSegmentFree (no margin on the legs,
  /// which a clearance walk would only sample; such a margin made the feasibility of a leg on
  /// a face depend on where the walk landed, and froze corners). Corners whose neighbours see
  /// each other go when they are straight or have a leg under 10 taut_clearance_m; two corners
  /// that close on one edge, neither of which can go alone, become one pushed off the edge.
  /// After each round the round's displacement is extrapolated (x1, 2, 4, ... 32 while it
  /// shortens and stays feasible): coordinate moves along a chain of corners converge only
  /// linearly. With taut_contacts, once converged, a leg that grazes an obstacle gets a corner
  /// where it touches (pushed off to twice the clearance), as long as each series of insertions
  /// pays. Rounds stop when one gains at most taut_convergence_ratio of the length. The changed
  /// span is resampled every delta and spliced in only when shorter and every piece is free and
  /// certified (chainFree), so it never lengthens the path; it honours the termination
  /// condition and the node cap.
  /// Measured with RrtRope, 20 seeds, delta 0.6 / 0.1 (rrt_rope_test asserts the bar): worst
  /// seed over the exact optimum side-gap wall 0.06% / 0.05%, over-under 0.05% / 0.05%, slot
  /// 0.00% / 0.00%, tilted L 0.0005%, Z corridor 0.19% / 0.04%, wall with hole 0.03% / 0.04%,
  /// pillar 0.006% / 0.001%, sphere 0.0005% (0.26% / 0.06% without the step). It costs a few
  /// milliseconds on those worlds (mean shortening 0.1-7 ms against 0.01-0.2 ms without).
  /// The splice checks each leg whole with isSegmentFree and each of its pieces by a clearance
  /// walk (not chainFree, whose isSegmentFree per piece refused nearly every env3 result: the
  /// planning map's isSegmentFree can refuse a piece of a segment it accepts whole).
  /// Off by default: on the lidar maps (rope_bench_planner, 50 seeds, delta 0.6) it lowers the
  /// median cost (env2 0.251% above the best-known against 0.356%, env3 1.396% against 2.104%)
  /// but costs 33 times the median total time on env2 (7.26 against 0.22 ms) and 20 times on
  /// env3 (68.3 against 3.4 ms): the planning map's clearance and segment queries of the moves
  /// dominate. RrtRopeOptions::restarts runs it once, on the best of the restarts (after the
  /// informed continuation, when that is on: RrtRope::tautAfterContinuation).
  bool taut_corners = false;
  /// When the corners have converged, give each leg that grazes an obstacle inside it (its
  /// clearance there below half its ends') a corner at the contact, and go on.
  bool taut_contacts = true;
  std::uint32_t taut_max_rounds = 200;    ///< cap on taut rounds (>= 1)
  double taut_convergence_ratio = 1e-6;   ///< stop once a round gains at most this share, [0, 1)
  double taut_min_move_gain_m = 1e-7;     ///< a move must gain more than this (>= 0)
  double taut_clearance_m = 1e-4;         ///< a moved corner keeps this clearance (> 0)
  int taut_halvings = 20;                 ///< bisection steps towards the line minimum (>= 1)
  /// Algorithm 1, line 16: after every shortcut the scan starts again at i = 0 (the paper's
  /// pseudo-code) instead of going on at i + 1 (its text, and the default). On its own it makes
  /// one pass a full convergence, at O(m^2) candidate pairs per shortcut (blocked pairs are
  /// answered from memory). On in paperExact().
  bool restart_after_shortcut = false;
  /// Cap on the nodes one shortening may insert (intermediate nodes of shortcuts, cut and slid
  /// corners, shifted wraps), in [1, kMaxNewNodes]. A shortcut that would go past it stops the
  /// shortening (ShortenStats::node_limit_reached) with the path as it stands, which is free:
  /// a delta tiny next to the path's length would otherwise insert millions of nodes. About
  /// 100 bytes a node, so the default caps the shortening near 100 MB.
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
  bool stopped = false;             ///< the termination condition cut the shortening short
  bool node_limit_reached = false;  ///< max_new_nodes cut it short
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
