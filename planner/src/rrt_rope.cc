#include "rope/planner/rrt_rope.h"

#include "solve_steps.h"
#include "rope/planner/certify.h"

#include <chrono>
#include <limits>

namespace rope::planner {
void RrtRopeOptions::validate() const {
  RrtConnectOptions{delta_m, use_epsilon, epsilon_m, max_tree_nodes}.validate();
  ShortenOptions s = shortening;
  s.delta_m = delta_m;
  s.validate();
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
    path = shortenTrees(counted, forest, options_.shortening, termination, &shorten_stats);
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
    if (options_.certify && !certifyPathRepairing(checker, path, poll)) {
      if (poll.fired()) {
        last_status = PlannerStatus::kTimeout;
        break;
      }
      last_status = PlannerStatus::kUncertified;
      continue;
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
  if (options_.shortening.taut_corners && !termination.shouldStop(result.stats.iterations)) {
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
  result.stats.find_s = find_s;
  result.stats.shorten_s = detail::secondsSince(t0) - find_s;
  result.stats.waypoints = best.size();
  result.stats.cost_m = pathCost_m(best);
  result.path = std::move(best);
  return finish();
}

}  // namespace rope::planner
