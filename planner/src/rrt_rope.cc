#include "rope/planner/rrt_rope.h"

#include "escape_gate.h"
#include "solve_steps.h"
#include "star_tree.h"
#include "rope/planner/certify.h"
#include "rope/planner/nearest_neighbors.h"
#include "rope/planner/rrt_star.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>

namespace rope::planner {
namespace {

// A join of the informed continuation is shortened in full only when one rope pass leaves it
// within this share of the best cost: most joins cannot win, and the full rounds are most of a
// join's cost; a tighter share drops joins that the rounds would have made the best
// (docs/benchmarks.md has what it saves).
constexpr double kQuickJoinSlack = 0.01;

// RRT*'s tree for the informed continuation: the rope's start tree `a`, breadth first from the
// root, without the subtrees whose nodes cannot beat `best_cost` (cost to come plus distance to
// the goal only grows down a tree).
detail::StarTree prunedStartTree(const Tree& a, const Vec3& goal, double best_cost) {
  detail::StarTree star;
  std::vector<std::vector<std::int32_t>> kids(a.size());
  for (std::size_t i = 1; i < a.size(); ++i) {
    const std::int32_t p = a.node(i).parent;
    if (p >= 0) kids[static_cast<std::size_t>(p)].push_back(static_cast<std::int32_t>(i));
  }
  std::vector<std::pair<std::int32_t, std::int32_t>> queue{{0, -1}};  // (node of a, parent)
  for (std::size_t q = 0; q < queue.size(); ++q) {
    const auto [i, par] = queue[q];
    const Vec3& p = a.node(static_cast<std::size_t>(i)).position_m;
    const double g = par < 0 ? 0.0 : star.costOf(par) + (p - star.at(par)).norm();
    // The root stays whatever the bound says: it is RRT*'s root, every sample's last resort.
    if (par >= 0 && g + (goal - p).norm() > best_cost) continue;
    const std::int32_t s = star.add(p, par);
    for (const std::int32_t k : kids[static_cast<std::size_t>(i)]) queue.emplace_back(k, s);
  }
  return star;
}

// A sample of the informed set (the prolate hyperspheroid with foci start and goal and
// transverse diameter best_cost) inside the bounds, in 100 draws at most (each counted in
// stats.samples); nullopt when every draw fell outside.
std::optional<Vec3> sampleInformedSet(const Vec3& start, const Vec3& goal, double best_cost,
                                      const Bounds& bounds, SplitMix64& rng, PlannerStats& stats) {
  for (int attempt = 0; attempt < 100; ++attempt) {
    ++stats.samples;
    const Vec3 q = sampleProlateHyperspheroid(start, goal, best_cost, rng);
    if (bounds.contains(q)) return q;
  }
  return std::nullopt;
}

// The shrinking radius of RRT* (1.1 gamma*, Karaman & Frazzoli 2011) for a tree of `nodes`
// nodes, on the informed set's measure when it is the smaller (Gammell et al. 2018), as RrtStar
// computes it; delta_m at least.
double continuationRadius(double volume, double best_cost, double c_min, std::size_t nodes,
                          double delta_m) {
  const double gamma =
      detail::rrtStarGamma(std::min(volume, detail::informedSetVolume(best_cost, c_min)));
  const double n = static_cast<double>(nodes + 1);
  return std::max(gamma * std::cbrt(std::log(n) / n), delta_m);
}

// The path from the start to star's node `added`, then from the goal tree's node `joined` to
// the goal.
std::vector<Vec3> joinedPath(const detail::StarTree& star, std::int32_t added, const Tree& b,
                             std::int32_t joined) {
  std::vector<Vec3> path = star.pathTo(added);
  for (const std::int32_t k : b.pathToRoot(joined)) {
    path.push_back(b.node(static_cast<std::size_t>(k)).position_m);
  }
  return path;
}

// The goal tree's nodes through which a path could still beat the rope, as join targets.
struct JoinTargets {
  NearestNeighbors index;
  std::vector<std::int32_t> node;  // the goal-tree node of each point of `index`
};

JoinTargets joinTargets(const Tree& b, const Vec3& start, double best_cost) {
  JoinTargets targets;
  for (std::size_t i = 0; i < b.size(); ++i) {
    const TreeNode& n = b.node(i);
    if (n.cost_m + (n.position_m - start).norm() > best_cost) continue;
    targets.index.add(n.position_m);
    targets.node.push_back(static_cast<std::int32_t>(i));
  }
  return targets;
}

// The goal-tree node that the new node `added` of `star`, at q, joins: the cheapest visible target
// within radius r (the nearest when none is within it) whose joined path is below join_below
// (a path through another corridor can be longer than the rope before its own rope pulls it
// taut); -1 when none, or when `poll` fires.
std::int32_t joinNode(const detail::StarTree& star, std::int32_t added, const Vec3& q, double r,
                      const JoinTargets& targets, const Tree& b, double join_below,
                      const CollisionChecker& checker, TerminationPoll& poll) {
  std::vector<std::size_t> hood = targets.index.withinRadius(q, r);
  if (hood.empty()) hood.push_back(targets.index.nearest(q));
  std::vector<std::pair<double, std::int32_t>> by_total;
  for (const std::size_t h : hood) {
    const TreeNode& n = b.node(static_cast<std::size_t>(targets.node[h]));
    by_total.emplace_back(star.costOf(added) + (q - n.position_m).norm() + n.cost_m,
                          targets.node[h]);
  }
  std::sort(by_total.begin(), by_total.end());
  for (const auto& [total, y] : by_total) {
    if (!(total < join_below) || poll.stop()) break;
    if (checker.isSegmentFree(q, b.node(static_cast<std::size_t>(y)).position_m)) return y;
  }
  return -1;
}

// The rope (shortenTrees) on `forest`, its work added to stats: segment checks, shortcuts,
// passes, and whether a node cap or the condition cut it short.
std::vector<Vec3> ropeOnTrees(const detail::CountingChecker& counted, Forest& forest,
                              const ShortenOptions& options,
                              const TerminationCondition& termination, PlannerStats& stats) {
  ShortenStats shorten_stats;
  const std::uint64_t before = counted.segment_checks;
  std::vector<Vec3> path = shortenTrees(counted, forest, options, termination, &shorten_stats);
  stats.shorten_segment_checks += counted.segment_checks - before;
  stats.shortcuts += shorten_stats.shortcuts;
  stats.shorten_passes += shorten_stats.passes;
  stats.node_limit_reached |= shorten_stats.node_limit_reached;
  stats.stopped_shortening |= shorten_stats.stopped;
  return path;
}

// With `certify`, certifies a restart's path (certifyFound, which may repair it): kTimeout when
// the condition cut it short, kUncertified when it failed; else (and without certify) kExact.
PlannerStatus certifiedNow(bool certify, const CollisionChecker& checker, std::vector<Vec3>& path,
                           const TerminationCondition& termination, PlannerStats& stats) {
  if (!certify) return PlannerStatus::kExact;
  TerminationPoll poll(termination, &stats.iterations);
  const FoundPathCertification c = detail::certifyFound(checker, path, poll, stats);
  if (c == FoundPathCertification::kStopped) return PlannerStatus::kTimeout;
  if (c == FoundPathCertification::kFailed) return PlannerStatus::kUncertified;
  return PlannerStatus::kExact;
}

// The taut step alone on a converged rope (options.shortening with taut_only).
ShortenOptions tautOnly(const RrtRopeOptions& options) {
  ShortenOptions o = options.shortening;
  o.taut_only = true;
  return o;
}

// `taut` when it is shorter than `than_m` and certifies (with options.certify), else nullopt.
std::optional<std::vector<Vec3>> ifShorterAndCertified(std::vector<Vec3> taut, double than_m,
                                                       const CollisionChecker& checker,
                                                       const RrtRopeOptions& options,
                                                       const TerminationCondition& termination,
                                                       PlannerStats& stats) {
  TerminationPoll poll(termination, &stats.iterations);
  if (pathCost_m(taut) < than_m &&
      (!options.certify || certifyPathRepairing(checker, taut, poll))) {
    return taut;
  }
  return std::nullopt;
}

// The taut step on a kept rope's `forest` (rewiring its trees): its path replaces `best` when
// shorter than best_cost and certified (recorded in stats.cost_over_time).
void tautOnKept(const detail::CountingChecker& counted, const CollisionChecker& checker,
                Forest& forest, const RrtRopeOptions& options,
                const TerminationCondition& termination, std::chrono::steady_clock::time_point t0,
                std::vector<Vec3>& best, double best_cost, PlannerStats& stats) {
  ShortenStats taut_stats;
  const std::uint64_t before = counted.segment_checks;
  std::vector<Vec3> taut =
      shortenTrees(counted, forest, tautOnly(options), termination, &taut_stats);
  stats.shorten_segment_checks += counted.segment_checks - before;
  if (auto kept =
          ifShorterAndCertified(std::move(taut), best_cost, checker, options, termination, stats)) {
    best = std::move(*kept);
    detail::recordBest(stats, detail::secondsSince(t0), pathCost_m(best));
  }
}

// The taut step alone on `path`, a converged rope: the taut path when it is shorter and
// certified, else nullopt. Its segment checks are added to stats.
std::optional<std::vector<Vec3>> tautOf(const detail::CountingChecker& counted,
                                        const CollisionChecker& checker,
                                        const RrtRopeOptions& options,
                                        const TerminationCondition& termination,
                                        const std::vector<Vec3>& path, PlannerStats& stats) {
  if (!options.shortening.taut_corners || path.size() < 2 ||
      termination.shouldStop(stats.iterations)) {
    return std::nullopt;
  }
  ShortenStats taut_stats;
  const std::uint64_t before = counted.segment_checks;
  std::vector<Vec3> taut = shortenPath(counted, path, tautOnly(options), termination, &taut_stats);
  stats.shorten_segment_checks += counted.segment_checks - before;
  return ifShorterAndCertified(std::move(taut), pathCost_m(path), checker, options, termination,
                               stats);
}

// `rope`, a better corridor's certified rope than the first path's (from a restart or the
// continuation), pulled taut when it can be: it replaces `best` when shorter.
void keepBetterCorridor(const detail::CountingChecker& counted, const CollisionChecker& checker,
                        const RrtRopeOptions& options, const TerminationCondition& termination,
                        std::chrono::steady_clock::time_point t0, const std::vector<Vec3>& rope,
                        std::vector<Vec3>& best, PlannerStats& stats) {
  std::optional<std::vector<Vec3>> taut =
      tautOf(counted, checker, options, termination, rope, stats);
  const std::vector<Vec3>& corridor = taut ? *taut : rope;
  if (pathCost_m(corridor) < pathCost_m(best)) {
    best = corridor;
    detail::recordBest(stats, detail::secondsSince(t0), pathCost_m(best));
  }
}

}  // namespace

void RrtRopeOptions::validate() const {
  RrtConnectOptions{delta_m, use_epsilon, epsilon_m, max_tree_nodes}.validate();
  ShortenOptions s = shortening;
  s.delta_m = delta_m;
  s.validate();
  if (continuation_patience < 1) {
    throw std::invalid_argument("RrtRopeOptions: continuation_patience: must be >= 1 (got 0)");
  }
  if (!(continuation_join_slack >= 0.0 && continuation_join_slack <= 10.0)) {
    throw std::invalid_argument(
        "RrtRopeOptions: continuation_join_slack: must be in [0, 10] (got " +
        std::to_string(continuation_join_slack) + ")");
  }
  if (!(continuation_min_gain >= 0.0 && continuation_min_gain < 1.0)) {
    throw std::invalid_argument("RrtRopeOptions: continuation_min_gain: must be in [0, 1) (got " +
                                std::to_string(continuation_min_gain) + ")");
  }
}

RrtRopeOptions RrtRopeOptions::paper(double delta_m, std::uint64_t seed) {
  RrtRopeOptions o;
  o.delta_m = delta_m;
  o.epsilon_m = delta_m;
  o.seed = seed;
  o.restarts = 0;
  o.shortening = ShortenOptions::paperExact(delta_m);
  return o;
}

RrtRopeOptions RrtRopeOptions::fast(double delta_m, std::uint64_t seed) {
  RrtRopeOptions o;
  o.delta_m = delta_m;
  o.epsilon_m = delta_m;
  o.seed = seed;
  return o;
}

RrtRopeOptions RrtRopeOptions::standard(double delta_m, std::uint64_t seed) {
  RrtRopeOptions o = fast(delta_m, seed);
  o.shortening.taut_corners = true;
  o.escape_when_promising = true;
  o.restarts = 3;
  o.informed_continuation = true;
  return o;
}

RrtRope::RrtRope(RrtRopeOptions options, std::string name)
    : options_(options), name_(std::move(name)), rng_(options.seed) {
  options_.validate();
  options_.shortening.delta_m = options_.delta_m;
}

PlanResult RrtRope::solve(const CollisionChecker& checker, const Vec3& start, const Vec3& goal,
                          const TerminationCondition& termination) {
  if ((options_.restarts > 0 || options_.escape_when_promising) && options_.shorten) {
    return solveWithRestarts(checker, start, goal, termination);
  }
  last_forest_.reset();
  last_raw_path_.clear();
  detail::SolveRun run = detail::beginSolve(checker, start, goal, rng_, options_.seed);
  if (!run.endpointsValid()) return run.finish();
  PlanResult& result = run.result;
  const detail::CountingChecker& counted = run.counted;

  const auto t0 = std::chrono::steady_clock::now();
  last_forest_ = std::make_unique<Forest>(start, goal);
  Forest& forest = *last_forest_;
  result.status = growRrtConnect(
      counted,
      {options_.delta_m, options_.use_epsilon, options_.epsilon_m, options_.max_tree_nodes},
      termination, rng_, forest, result.stats);
  result.stats.find_s = detail::secondsSince(t0);
  result.stats.nodes_a_found = forest.a.size();
  result.stats.nodes_b_found = forest.b.size();
  if (result.status != PlannerStatus::kExact) {
    result.stats.nodes_a = forest.a.size();
    result.stats.nodes_b = forest.b.size();
    return run.finish();
  }
  const auto t1 = std::chrono::steady_clock::now();
  std::vector<Vec3> path = rawPath(forest);
  last_raw_path_ = path;
  result.stats.waypoints_found = path.size();
  result.stats.cost_found_m = pathCost_m(path);
  if (options_.shorten) {
    // With the continuation the taut step runs once, at its end (tautOf).
    ShortenOptions first = options_.shortening;
    if (options_.informed_continuation) first.taut_corners = false;
    path = ropeOnTrees(counted, forest, first, termination, result.stats);
  }
  result.stats.nodes_a = forest.a.size();
  result.stats.nodes_b = forest.b.size();
  TerminationPoll poll(termination);
  detail::recordPath(checker, options_.certify, std::move(path), t1, result, poll);
  if (options_.informed_continuation && options_.shorten &&
      result.status == PlannerStatus::kExact) {
    detail::recordBest(result.stats, detail::secondsSince(t0), result.stats.cost_m);
    double record_below = result.stats.cost_m;
    continueInformed(counted, checker, start, goal, termination, t0, result.path, record_below,
                     result.stats);
    if (auto taut = tautOf(counted, checker, options_, termination, result.path, result.stats)) {
      result.path = std::move(*taut);
      detail::recordBest(result.stats, detail::secondsSince(t0), pathCost_m(result.path));
    }
    result.stats.cost_m = pathCost_m(result.path);
    result.stats.waypoints = result.path.size();
    result.stats.shorten_s = detail::secondsSince(t1);
  }
  return run.finish();
}

PlanResult RrtRope::solveWithRestarts(const CollisionChecker& checker, const Vec3& start,
                                      const Vec3& goal, const TerminationCondition& termination) {
  last_forest_.reset();
  last_raw_path_.clear();
  // Not re-seeded here: each search seeds the engine itself (below).
  detail::SolveRun run = detail::beginSolve(checker, start, goal);
  if (!run.endpointsValid()) return run.finish();
  PlanResult& result = run.result;
  const detail::CountingChecker& counted = run.counted;

  const auto t0 = std::chrono::steady_clock::now();
  ShortenOptions each = options_.shortening;
  each.taut_corners = false;  // on the first rope and on the corridor kept at the end (below)
  const bool taut = options_.shortening.taut_corners;
  // The best path so far (the first rope, taut) and the best corridor's certified rope (the
  // restarts and the continuation compare ropes with ropes).
  std::vector<Vec3> best;
  std::vector<Vec3> rope;
  double rope_cost = std::numeric_limits<double>::infinity();
  bool rope_is_first = true;
  PlannerStatus last_status = PlannerStatus::kTimeout;
  double find_s = 0.0;
  bool escape = true;  // restarts and the continuation run (escape_when_promising may say no)
  SplitMix64 seeds(options_.seed);
  for (std::uint32_t k = 0; k <= options_.restarts; ++k) {
    // The first search is the plain one (seed as given); the others draw their seeds.
    rng_ = SplitMix64(k == 0 ? options_.seed : seeds.next());
    if (k > 0 && termination.shouldStop(result.stats.iterations)) break;
    auto forest = std::make_unique<Forest>(start, goal);
    const auto ts = std::chrono::steady_clock::now();
    last_status = growRrtConnect(
        counted,
        {options_.delta_m, options_.use_epsilon, options_.epsilon_m, options_.max_tree_nodes},
        termination, rng_, *forest, result.stats);
    find_s += detail::secondsSince(ts);
    if (last_status != PlannerStatus::kExact) break;  // the condition or a node cap fired
    std::vector<Vec3> path = rawPath(*forest);
    if (k == 0) {
      last_raw_path_ = path;
      result.stats.waypoints_found = path.size();
      result.stats.cost_found_m = pathCost_m(path);
      result.stats.nodes_a_found = forest->a.size();
      result.stats.nodes_b_found = forest->b.size();
    }
    path = ropeOnTrees(counted, *forest, each, termination, result.stats);
    if (!(pathCost_m(path) < rope_cost)) continue;
    // Certified now, so that a condition firing in a later search still leaves a path.
    last_status = certifiedNow(options_.certify, checker, path, termination, result.stats);
    if (last_status == PlannerStatus::kTimeout) break;
    if (last_status == PlannerStatus::kUncertified) continue;
    rope = path;
    rope_cost = pathCost_m(rope);
    rope_is_first = best.empty();
    detail::recordBest(result.stats, detail::secondsSince(t0), rope_cost);
    if (best.empty()) {
      // The first path, then at once (anytime) the taut step on it.
      best = std::move(path);
      if (taut && !termination.shouldStop(result.stats.iterations)) {
        tautOnKept(counted, checker, *forest, options_, termination, t0, best, rope_cost,
                   result.stats);
      }
    } else if (!taut && rope_cost < pathCost_m(best)) {
      best = std::move(path);
    }
    last_forest_ = std::move(forest);
    if (k == 0 && options_.escape_when_promising) {
      TerminationPoll gate_poll(termination, &result.stats.iterations);
      escape = detail::escapeCanPay(counted, best, gate_poll);
      if (!escape) break;
    }
  }
  if (best.empty()) {
    result.status = last_status;
    result.stats.find_s = find_s;
    result.stats.shorten_s = detail::secondsSince(t0) - find_s;
    return run.finish();
  }
  if (options_.informed_continuation && escape) {
    double record_below = pathCost_m(best);
    if (continueInformed(counted, checker, start, goal, termination, t0, rope, record_below,
                         result.stats)) {
      rope_is_first = false;
      if (!taut && pathCost_m(rope) < pathCost_m(best)) best = rope;
    }
  }
  // The taut step on a better corridor than the first (from a restart or the continuation).
  if (taut && !rope_is_first) {
    keepBetterCorridor(counted, checker, options_, termination, t0, rope, best, result.stats);
  }
  result.status = PlannerStatus::kExact;
  result.stats.nodes_a = last_forest_->a.size();
  result.stats.nodes_b = last_forest_->b.size();
  result.stats.waypoints = best.size();
  result.stats.cost_m = pathCost_m(best);
  result.path = std::move(best);
  result.stats.find_s = find_s;
  result.stats.shorten_s = detail::secondsSince(t0) - find_s;
  return run.finish();
}

bool RrtRope::continueInformed(const CollisionChecker& counted, const CollisionChecker& checker,
                               const Vec3& start, const Vec3& goal,
                               const TerminationCondition& termination,
                               std::chrono::steady_clock::time_point t0, std::vector<Vec3>& path,
                               double& record_below, PlannerStats& stats) {
  if (last_forest_ == nullptr || path.size() < 2) return false;
  const Forest& forest = *last_forest_;
  double best_cost = pathCost_m(path);
  bool improved = false;
  const double keep_below = 1.0 - options_.continuation_min_gain;
  const double c_min = (goal - start).norm();
  // No path is shorter than the segment from start to goal, so a rope within the gain of it
  // (straight, as in open space) cannot be beaten. Such a rope is the segment cut into collinear
  // pieces every delta, whose lengths can sum to less than c_min by rounding: every node then
  // fails the bound below, the start included.
  if (!(c_min < best_cost * keep_below)) return false;
  detail::StarTree star = prunedStartTree(forest.a, goal, best_cost);
  const JoinTargets targets = joinTargets(forest.b, start, best_cost);
  if (targets.node.empty()) return false;

  const Bounds bounds = counted.bounds();
  const double volume = bounds.size_m().prod();
  // Joins are rope-shortened without the taut step, which the caller runs on the path kept.
  ShortenOptions join_shortening = options_.shortening;
  join_shortening.taut_corners = false;
  ShortenOptions quick_shortening = join_shortening;
  quick_shortening.converge = false;
  quick_shortening.refine_corners = false;
  quick_shortening.shift_wraps_m = 0.0;
  TerminationPoll poll(termination, &stats.iterations);
  std::uint64_t stall = 0;
  std::uint64_t since_join = options_.continuation_join_interval;  // a join may come at once
  while (stall < options_.continuation_patience && !poll.stopNow()) {
    ++stats.iterations;
    ++stall;
    ++since_join;
    const std::optional<Vec3> sample =
        sampleInformedSet(start, goal, best_cost, bounds, rng_, stats);
    if (!sample) continue;
    const Vec3 q = *sample;
    const auto near = static_cast<std::int32_t>(star.index.nearest(q));
    if ((q - star.at(near)).norm() <= 0.0 || !counted.isSegmentFree(star.at(near), q)) continue;
    const double r = continuationRadius(volume, best_cost, c_min, star.size(), options_.delta_m);
    const std::int32_t added =
        detail::insertWithRewiring(star, q, near, r, counted, poll, goal, best_cost);
    if (added < 0 || since_join < options_.continuation_join_interval) continue;
    const double join_below = best_cost * (1.0 + options_.continuation_join_slack);
    const std::int32_t joined =
        joinNode(star, added, q, r, targets, forest.b, join_below, counted, poll);
    if (joined < 0) continue;
    since_join = 0;
    ShortenStats shorten_stats;
    // One rope pass first: most joins cannot beat the best even pulled taut, and one pass tells
    // (it takes most of what the rounds would); only a join within kQuickJoinSlack of the best
    // gets the full shortening.
    std::vector<Vec3> shortened = shortenPath(counted, joinedPath(star, added, forest.b, joined),
                                              quick_shortening, termination, &shorten_stats);
    if (!(pathCost_m(shortened) < best_cost * (1.0 + kQuickJoinSlack))) continue;
    shortened = shortenPath(counted, shortened, join_shortening, termination, &shorten_stats);
    stats.stopped_shortening |= shorten_stats.stopped;
    const double cost = pathCost_m(shortened);
    if (!(cost < best_cost * keep_below)) continue;
    TerminationPoll certify_poll(termination, &stats.iterations);
    if (options_.certify && !certifyPathRepairing(checker, shortened, certify_poll)) {
      if (certify_poll.fired()) break;
      continue;
    }
    best_cost = pathCost_m(shortened);
    path = std::move(shortened);
    improved = true;
    stall = 0;
    if (best_cost < record_below) {
      record_below = best_cost;
      detail::recordBest(stats, detail::secondsSince(t0), best_cost);
    }
  }
  return improved;
}

}  // namespace rope::planner
