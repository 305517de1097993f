#include "rope/planner/rrt_rope.h"

#include "solve_steps.h"
#include "star_tree.h"
#include "rope/planner/certify.h"
#include "rope/planner/nearest_neighbors.h"
#include "rope/planner/rrt_star.h"

#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace rope::planner {
void RrtRopeOptions::validate() const {
  RrtConnectOptions{delta_m, use_epsilon, epsilon_m, max_tree_nodes}.validate();
  ShortenOptions s = shortening;
  s.delta_m = delta_m;
  s.validate();
  if (continuation_patience < 1) {
    throw std::invalid_argument("RrtRopeOptions: continuation_patience: must be >= 1 (got 0)");
  }
  if (!(continuation_join_slack >= 0.0 && continuation_join_slack <= 10.0)) {
    throw std::invalid_argument("RrtRopeOptions: continuation_join_slack: must be in [0, 10] (got " +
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

RrtRope::RrtRope(RrtRopeOptions options, std::string name)
    : options_(options), name_(std::move(name)), rng_(options.seed) {
  options_.validate();
  options_.shortening.delta_m = options_.delta_m;
}

PlanResult RrtRope::solve(const CollisionChecker& checker, const Vec3& start, const Vec3& goal,
                          const TerminationCondition& termination) {
  if (options_.restarts > 0 && options_.shorten) {
    return solveWithRestarts(checker, start, goal, termination);
  }
  PlanResult result;
  rng_ = SplitMix64(options_.seed);
  last_forest_.reset();
  last_raw_path_.clear();
  detail::CountingChecker counted(checker);
  result.status = checkEndpoints(counted, start, goal);
  auto finish = [&] { return detail::finishCounted(result, counted); };
  if (result.status != PlannerStatus::kExact) return finish();

  const auto t0 = std::chrono::steady_clock::now();
  last_forest_ = std::make_unique<Forest>(start, goal);
  Forest& forest = *last_forest_;
  result.status = growRrtConnect(counted, {options_.delta_m, options_.use_epsilon,
                                           options_.epsilon_m, options_.max_tree_nodes},
                                 termination, rng_, forest, result.stats);
  result.stats.find_s = detail::secondsSince(t0);
  result.stats.nodes_a_found = forest.a.size();
  result.stats.nodes_b_found = forest.b.size();
  if (result.status != PlannerStatus::kExact) {
    result.stats.nodes_a = forest.a.size();
    result.stats.nodes_b = forest.b.size();
    return finish();
  }
  const auto t1 = std::chrono::steady_clock::now();
  std::vector<Vec3> path = rawPath(forest);
  last_raw_path_ = path;
  result.stats.waypoints_found = path.size();
  result.stats.cost_found_m = pathCost_m(path);
  if (options_.shorten) {
    ShortenStats shorten_stats;
    const std::uint64_t before = counted.segment_checks;
    // With the continuation the taut step runs once, at its end (tautAfterContinuation).
    ShortenOptions first = options_.shortening;
    if (options_.informed_continuation) first.taut_corners = false;
    path = shortenTrees(counted, forest, first, termination, &shorten_stats);
    result.stats.shorten_segment_checks = counted.segment_checks - before;
    result.stats.stopped_shortening = shorten_stats.stopped;
    result.stats.node_limit_reached = shorten_stats.node_limit_reached;
    result.stats.shortcuts = shorten_stats.shortcuts;
    result.stats.shorten_passes = shorten_stats.passes;
  }
  result.stats.nodes_a = forest.a.size();
  result.stats.nodes_b = forest.b.size();
  TerminationPoll poll(termination);
  detail::recordPath(checker, options_.certify, std::move(path), t1, result, poll);
  if (options_.informed_continuation && options_.shorten && result.status == PlannerStatus::kExact) {
    result.stats.cost_over_time.push_back({detail::secondsSince(t0), result.stats.cost_m});
    continueInformed(counted, checker, start, goal, termination, t0, result);
    const std::uint64_t before = counted.segment_checks;
    tautAfterContinuation(counted, checker, termination, t0, result);
    result.stats.shorten_segment_checks += counted.segment_checks - before;
    result.stats.shorten_s = detail::secondsSince(t1);
  }
  return finish();
}

PlanResult RrtRope::solveWithRestarts(const CollisionChecker& checker, const Vec3& start,
                                      const Vec3& goal, const TerminationCondition& termination) {
  PlanResult result;
  last_forest_.reset();
  last_raw_path_.clear();
  detail::CountingChecker counted(checker);
  result.status = checkEndpoints(counted, start, goal);
  auto finish = [&] { return detail::finishCounted(result, counted); };
  if (result.status != PlannerStatus::kExact) return finish();

  const auto t0 = std::chrono::steady_clock::now();
  ShortenOptions each = options_.shortening;
  each.taut_corners = false;  // once, on the kept path
  std::vector<Vec3> best;
  double best_cost = std::numeric_limits<double>::infinity();
  PlannerStatus last_status = PlannerStatus::kTimeout;
  double find_s = 0.0;
  SplitMix64 seeds(options_.seed);
  for (std::uint32_t k = 0; k <= options_.restarts; ++k) {
    // The first search is the plain one (seed as given); the others draw their seeds.
    rng_ = SplitMix64(k == 0 ? options_.seed : seeds.next());
    if (k > 0 && termination.shouldStop(result.stats.iterations)) break;
    auto forest = std::make_unique<Forest>(start, goal);
    const auto ts = std::chrono::steady_clock::now();
    last_status = growRrtConnect(counted, {options_.delta_m, options_.use_epsilon,
                                           options_.epsilon_m, options_.max_tree_nodes},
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
    ShortenStats shorten_stats;
    const std::uint64_t before = counted.segment_checks;
    path = shortenTrees(counted, *forest, each, termination, &shorten_stats);
    result.stats.shorten_segment_checks += counted.segment_checks - before;
    result.stats.shortcuts += shorten_stats.shortcuts;
    result.stats.shorten_passes += shorten_stats.passes;
    result.stats.node_limit_reached |= shorten_stats.node_limit_reached;
    result.stats.stopped_shortening |= shorten_stats.stopped;
    const double cost = pathCost_m(path);
    if (!(cost < best_cost)) continue;
    // Certified now, so that a condition firing in a later search still leaves a path.
    TerminationPoll poll(termination, &result.stats.iterations);
    if (options_.certify) {
      const FoundPathCertification c = detail::certifyFound(checker, path, poll, result.stats);
      if (c == FoundPathCertification::kStopped) {
        last_status = PlannerStatus::kTimeout;
        break;
      }
      if (c == FoundPathCertification::kFailed) {
        last_status = PlannerStatus::kUncertified;
        continue;
      }
    }
    last_status = PlannerStatus::kExact;
    best = std::move(path);
    best_cost = pathCost_m(best);
    result.stats.cost_over_time.push_back({detail::secondsSince(t0), best_cost});
    last_forest_ = std::move(forest);
  }
  if (best.empty()) {
    result.status = last_status;
    result.stats.find_s = find_s;
    result.stats.shorten_s = detail::secondsSince(t0) - find_s;
    return finish();
  }
  // With the continuation, the taut step waits for its end (below): it polishes the corridor
  // finally kept, once, instead of every join's.
  if (options_.shortening.taut_corners && !options_.informed_continuation &&
      !termination.shouldStop(result.stats.iterations)) {
    ShortenStats taut_stats;
    const std::uint64_t before = counted.segment_checks;
    std::vector<Vec3> taut =
        shortenTrees(counted, *last_forest_, options_.shortening, termination, &taut_stats);
    result.stats.shorten_segment_checks += counted.segment_checks - before;
    TerminationPoll poll(termination, &result.stats.iterations);
    if (pathCost_m(taut) < best_cost &&
        (!options_.certify || certifyPathRepairing(checker, taut, poll))) {
      best = std::move(taut);
      result.stats.cost_over_time.push_back({detail::secondsSince(t0), pathCost_m(best)});
    }
  }
  result.status = PlannerStatus::kExact;
  result.stats.nodes_a = last_forest_->a.size();
  result.stats.nodes_b = last_forest_->b.size();
  result.stats.waypoints = best.size();
  result.stats.cost_m = pathCost_m(best);
  result.path = std::move(best);
  if (options_.informed_continuation) {
    continueInformed(counted, checker, start, goal, termination, t0, result);
    const std::uint64_t before = counted.segment_checks;
    tautAfterContinuation(counted, checker, termination, t0, result);
    result.stats.shorten_segment_checks += counted.segment_checks - before;
  }
  result.stats.find_s = find_s;
  result.stats.shorten_s = detail::secondsSince(t0) - find_s;
  return finish();
}

void RrtRope::tautAfterContinuation(const CollisionChecker& counted,
                                    const CollisionChecker& checker,
                                    const TerminationCondition& termination,
                                    std::chrono::steady_clock::time_point t0, PlanResult& result) {
  if (!options_.shortening.taut_corners || result.path.size() < 2 ||
      termination.shouldStop(result.stats.iterations)) {
    return;
  }
  ShortenStats taut_stats;
  std::vector<Vec3> taut =
      shortenPath(counted, result.path, options_.shortening, termination, &taut_stats);
  TerminationPoll poll(termination, &result.stats.iterations);
  if (pathCost_m(taut) < result.stats.cost_m &&
      (!options_.certify || certifyPathRepairing(checker, taut, poll))) {
    result.path = std::move(taut);
    result.stats.cost_m = pathCost_m(result.path);
    result.stats.waypoints = result.path.size();
    result.stats.cost_over_time.push_back({detail::secondsSince(t0), result.stats.cost_m});
  }
}

void RrtRope::continueInformed(const CollisionChecker& counted, const CollisionChecker& checker,
                               const Vec3& start, const Vec3& goal,
                               const TerminationCondition& termination,
                               std::chrono::steady_clock::time_point t0, PlanResult& result) {
  if (last_forest_ == nullptr || result.path.size() < 2) return;
  const Forest& forest = *last_forest_;
  double best_cost = pathCost_m(result.path);
  const double keep_below = 1.0 - options_.continuation_min_gain;
  const double c_min = (goal - start).norm();
  // No path is shorter than the segment from start to goal, so a rope within the gain of it
  // (straight, as in open space) cannot be beaten. Such a rope is the segment cut into collinear
  // pieces every delta, whose lengths can sum to less than c_min by rounding: every node then
  // fails the bound below, the start included.
  if (!(c_min < best_cost * keep_below)) return;

  // RRT*'s tree: the rope's start tree, breadth first from the root, without the subtrees whose
  // nodes cannot beat the rope (cost to come plus distance to the goal only grows down a tree).
  detail::StarTree star;
  {
    const Tree& a = forest.a;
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
  }
  // The goal tree's nodes through which a path could still beat the rope, as join targets.
  const Tree& b = forest.b;
  NearestNeighbors targets;
  std::vector<std::int32_t> target_node;
  for (std::size_t i = 0; i < b.size(); ++i) {
    const TreeNode& n = b.node(i);
    if (n.cost_m + (n.position_m - start).norm() > best_cost) continue;
    targets.add(n.position_m);
    target_node.push_back(static_cast<std::int32_t>(i));
  }
  if (target_node.empty()) return;

  const Bounds bounds = counted.bounds();
  const double volume = bounds.size_m().prod();
  // The shrinking radius of RRT* (1.1 gamma*, Karaman & Frazzoli 2011) on the informed set's
  // measure when it is the smaller (Gammell et al. 2018), as RrtStar computes it.
  auto radius = [&] {
    const double gamma =
        detail::rrtStarGamma(std::min(volume, detail::informedSetVolume(best_cost, c_min)));
    const double n = static_cast<double>(star.size() + 1);
    return std::max(gamma * std::cbrt(std::log(n) / n), options_.delta_m);
  };

  // Joins are rope-shortened without the taut step, which runs once on the path kept at the end
  // (solveWithRestarts).
  ShortenOptions join_shortening = options_.shortening;
  join_shortening.taut_corners = false;
  TerminationPoll poll(termination, &result.stats.iterations);
  std::uint64_t stall = 0;
  std::uint64_t since_join = options_.continuation_join_interval;  // a join may come at once
  while (stall < options_.continuation_patience && !poll.stopNow()) {
    ++result.stats.iterations;
    ++stall;
    ++since_join;
    Vec3 q;
    bool inside = false;
    for (int attempt = 0; attempt < 100 && !inside; ++attempt) {
      ++result.stats.samples;
      q = sampleProlateHyperspheroid(start, goal, best_cost, rng_);
      inside = bounds.contains(q);
    }
    if (!inside) continue;
    const auto near = static_cast<std::int32_t>(star.index.nearest(q));
    if ((q - star.at(near)).norm() <= 0.0 || !counted.isSegmentFree(star.at(near), q)) continue;
    const double r = radius();
    const std::int32_t added =
        detail::insertWithRewiring(star, q, near, r, counted, poll, goal, best_cost);
    if (added < 0 || since_join < options_.continuation_join_interval) continue;
    // Join the new node to the goal tree: the cheapest visible target within the radius, when
    // the joined path is at most join_slack above the best (a path through another corridor
    // can be longer than the rope before its own rope pulls it taut).
    std::vector<std::size_t> hood = targets.withinRadius(q, r);
    if (hood.empty()) hood.push_back(targets.nearest(q));
    std::vector<std::pair<double, std::int32_t>> by_total;
    for (const std::size_t h : hood) {
      const TreeNode& n = b.node(static_cast<std::size_t>(target_node[h]));
      by_total.emplace_back(star.costOf(added) + (q - n.position_m).norm() + n.cost_m,
                            target_node[h]);
    }
    std::sort(by_total.begin(), by_total.end());
    std::int32_t joined = -1;
    const double join_below = best_cost * (1.0 + options_.continuation_join_slack);
    for (const auto& [total, y] : by_total) {
      if (!(total < join_below) || poll.stop()) break;
      if (counted.isSegmentFree(q, b.node(static_cast<std::size_t>(y)).position_m)) {
        joined = y;
        break;
      }
    }
    if (joined < 0) continue;
    since_join = 0;
    std::vector<Vec3> path = star.pathTo(added);
    for (const std::int32_t k : b.pathToRoot(joined)) {
      path.push_back(b.node(static_cast<std::size_t>(k)).position_m);
    }
    ShortenStats shorten_stats;
    std::vector<Vec3> shortened =
        shortenPath(counted, path, join_shortening, termination, &shorten_stats);
    result.stats.stopped_shortening |= shorten_stats.stopped;
    const double cost = pathCost_m(shortened);
    if (!(cost < best_cost * keep_below)) continue;
    TerminationPoll certify_poll(termination, &result.stats.iterations);
    if (options_.certify && !certifyPathRepairing(checker, shortened, certify_poll)) {
      if (certify_poll.fired()) break;
      continue;
    }
    best_cost = pathCost_m(shortened);
    result.path = std::move(shortened);
    result.stats.cost_over_time.push_back({detail::secondsSince(t0), best_cost});
    stall = 0;
  }
  result.stats.cost_m = pathCost_m(result.path);
  result.stats.waypoints = result.path.size();
}

}  // namespace rope::planner
