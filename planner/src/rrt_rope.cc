#include "rope/planner/rrt_rope.h"

#include "solve_steps.h"
#include "rope/planner/certify.h"

#include <chrono>

namespace rope::planner {
void RrtRopeOptions::validate() const {
  RrtConnectOptions{delta_m, use_epsilon, epsilon_m, max_tree_nodes}.validate();
  ShortenOptions s = shortening;
  s.delta_m = delta_m;
  s.validate();
}

RrtRope::RrtRope(RrtRopeOptions options, std::string name)
    : options_(options), name_(std::move(name)), rng_(options.seed) {
  options_.validate();
  options_.shortening.delta_m = options_.delta_m;
}

PlanResult RrtRope::solve(const CollisionChecker& checker, const Vec3& start, const Vec3& goal,
                          const TerminationCondition& termination) {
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

}  // namespace rope::planner
