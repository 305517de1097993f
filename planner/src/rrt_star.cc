#include "rope/planner/rrt_star.h"

#include "solve_steps.h"
#include "star_tree.h"
#include "rope/planner/certify.h"
#include "rope/planner/nearest_neighbors.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>
#include <vector>

namespace rope::planner {
namespace {

void fail(const char* field, const char* what, double v) {
  throw std::invalid_argument(std::string("RrtStarOptions: ") + field + ": " + what + " (got " +
                              std::to_string(v) + ")");
}

Vec3 uniformIn(const Bounds& b, SplitMix64& rng) {
  return {rng.uniform(b.min_m.x(), b.max_m.x()), rng.uniform(b.min_m.y(), b.max_m.y()),
          rng.uniform(b.min_m.z(), b.max_m.z())};
}

}  // namespace

void RrtStarOptions::validate() const {
  if (!std::isfinite(epsilon_m) || epsilon_m <= 0.0) {
    fail("epsilon_m", "must be positive and finite", epsilon_m);
  }
  if (!(goal_bias >= 0.0 && goal_bias <= 1.0)) fail("goal_bias", "must be in [0, 1]", goal_bias);
  if (!std::isfinite(rewire_radius_m) || rewire_radius_m < 0.0) {
    fail("rewire_radius_m", "must be finite and >= 0 (0: shrinking radius)", rewire_radius_m);
  }
  if (!std::isfinite(gamma_m) || gamma_m < 0.0) {
    fail("gamma_m", "must be finite and >= 0 (0: from the bounds' volume)", gamma_m);
  }
}

Vec3 sampleProlateHyperspheroid(const Vec3& a, const Vec3& b, double diameter_m,
                                SplitMix64& rng) {
  const double c_min = (b - a).norm();
  const double c = std::max(diameter_m, c_min);
  // Uniform in the unit ball by rejection from the cube (fixed draw order, portable).
  Vec3 ball;
  do {
    ball = Vec3(rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0));
  } while (ball.squaredNorm() > 1.0);
  const double conjugate = std::sqrt(std::max(0.0, c * c - c_min * c_min)) / 2.0;
  const Vec3 scaled(ball.x() * c / 2.0, ball.y() * conjugate, ball.z() * conjugate);
  const Eigen::Matrix3d rotation =
      c_min > 0.0 ? Eigen::Quaterniond::FromTwoVectors(Vec3::UnitX(), (b - a) / c_min)
                        .toRotationMatrix()
                  : Eigen::Matrix3d::Identity();
  return (a + b) / 2.0 + rotation * scaled;
}

RrtStar::RrtStar(RrtStarOptions options, std::string name)
    : options_(options), name_(std::move(name)), rng_(options.seed) {
  options_.validate();
}

PlanResult RrtStar::solve(const CollisionChecker& checker, const Vec3& start, const Vec3& goal,
                          const TerminationCondition& termination) {
  PlanResult result;
  rng_ = SplitMix64(options_.seed);
  detail::CountingChecker counted(checker);
  result.status = checkEndpoints(counted, start, goal);
  auto finish = [&] { return detail::finishCounted(result, counted); };
  if (result.status != PlannerStatus::kExact) return finish();

  const auto t0 = std::chrono::steady_clock::now();
  const Bounds bounds = counted.bounds();
  const double eps = options_.epsilon_m;
  const double volume = bounds.size_m().prod();
  const double gamma = options_.gamma_m > 0.0 ? options_.gamma_m : detail::rrtStarGamma(volume);
  const double c_min = (goal - start).norm();

  detail::StarTree tree;
  tree.add(start, -1);
  TerminationPoll poll(termination, &result.stats.iterations);
  std::int32_t goal_node = -1;
  bool found = false;

  // Volume of the informed set, once a path exists (else the bounds').
  auto informedVolume = [&] {
    if (!options_.informed || goal_node < 0) return volume;
    return std::min(volume, detail::informedSetVolume(tree.costOf(goal_node), c_min));
  };
  auto radius = [&] {
    if (options_.rewire_radius_m > 0.0) return options_.rewire_radius_m;
    const double n = static_cast<double>(tree.position.size() + 1);
    // With informed sampling the measure of the informed set replaces the bounds' (Gammell et
    // al. 2018), so the neighbourhoods keep shrinking as the samples concentrate.
    const double g = options_.gamma_m > 0.0 || informedVolume() >= volume
                         ? gamma
                         : gamma * std::cbrt(informedVolume() / volume);
    const double r = g * std::cbrt(std::log(n) / n);
    return options_.use_epsilon ? std::min(r, eps) : r;
  };

  // Adds x under its cheapest free neighbour and rewires the neighbours through it.
  auto insert = [&](const Vec3& x, std::int32_t near) -> std::int32_t {
    return detail::insertWithRewiring(tree, x, near, radius(), counted, poll, goal,
                                      std::numeric_limits<double>::infinity());
  };

  // The best path is certified whenever it improves, so that the answer at the deadline is a
  // certified path without any work after it (certification is polled like the search).
  std::vector<Vec3> certified;
  double certified_cost = std::numeric_limits<double>::infinity();
  bool uncertified = false;  // an improved path failed its certification
  double certify_s = 0.0;
  auto certifyBest = [&] {
    if (!options_.certify || goal_node < 0 || !(tree.costOf(goal_node) < certified_cost)) return;
    const auto tc = std::chrono::steady_clock::now();
    certified_cost = tree.costOf(goal_node);  // tried once per improvement
    std::vector<Vec3> path = tree.pathTo(goal_node);
    if (certifyPathRepairing(checker, path, poll)) {
      certified = std::move(path);
      const double t_s = detail::secondsSince(t0);
      result.stats.cost_over_time.push_back({t_s, pathCost_m(certified)});
      if (options_.on_improved) options_.on_improved(t_s, certified);
    } else if (!poll.fired()) {
      uncertified = true;
    }
    certify_s += detail::secondsSince(tc);
  };

  while (!poll.stopNow()) {
    ++result.stats.iterations;
    Vec3 q;
    if (rng_.uniform01() < options_.goal_bias) {
      q = goal;
      ++result.stats.samples;
    } else if (options_.informed && found) {
      const double c_best = tree.costOf(goal_node);
      // Sample the smaller of the two sets, reject outside the other.
      const bool in_ellipsoid = informedVolume() < volume;
      for (int attempt = 0;; ++attempt) {
        ++result.stats.samples;
        if (in_ellipsoid) {
          q = sampleProlateHyperspheroid(start, goal, c_best, rng_);
          if (bounds.contains(q)) break;
        } else {
          q = uniformIn(bounds, rng_);
          if ((q - start).norm() + (q - goal).norm() <= c_best) break;
        }
        if (attempt == 10000) {  // numerically empty intersection: fall back to the bounds
          q = uniformIn(bounds, rng_);
          break;
        }
      }
    } else {
      q = uniformIn(bounds, rng_);
      ++result.stats.samples;
    }
    const auto near = static_cast<std::int32_t>(tree.index.nearest(q));
    const Vec3 from = tree.at(near);
    const double d = (q - from).norm();
    if (d <= 0.0) continue;
    const Vec3 x = options_.use_epsilon && d > eps ? Vec3(from + (q - from) * (eps / d)) : q;
    if (!counted.isSegmentFree(from, x)) continue;
    const std::int32_t added = insert(x, near);
    certifyBest();
    if (added < 0 || goal_node >= 0) continue;
    if (x == goal) {
      goal_node = added;
    } else {
      const double reach = options_.use_epsilon ? eps : radius();
      if ((goal - x).norm() <= reach && counted.isSegmentFree(x, goal)) {
        goal_node = insert(goal, added);
      }
    }
    if (goal_node >= 0) {
      found = true;
      const auto first = tree.pathTo(goal_node);
      result.stats.cost_found_m = pathCost_m(first);
      result.stats.waypoints_found = first.size();
      certifyBest();
      if (options_.stop_at_first_path && (!options_.certify || !certified.empty())) break;
    }
  }
  result.stats.find_s = detail::secondsSince(t0);
  result.stats.nodes_a_found = tree.position.size();
  result.stats.nodes_a = tree.position.size();
  if (!found) {
    result.status = PlannerStatus::kTimeout;
    return finish();
  }
  std::vector<Vec3> path;
  if (!options_.certify) {
    path = tree.pathTo(goal_node);
  } else if (!certified.empty()) {
    path = std::move(certified);
  } else {
    result.status = uncertified ? PlannerStatus::kUncertified : PlannerStatus::kTimeout;
  }
  result.stats.find_s -= certify_s;
  result.stats.shorten_s = certify_s;
  result.stats.waypoints = path.size();
  result.stats.cost_m = pathCost_m(path);
  result.path = std::move(path);
  return finish();
}

}  // namespace rope::planner
