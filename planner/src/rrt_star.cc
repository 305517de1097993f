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

// One query of RrtStar: the tree, the goal's node once it has joined, and the best path
// certified so far.
class StarSearch {
 public:
  StarSearch(const RrtStarOptions& options, const Bounds& bounds, const Vec3& start,
             const Vec3& goal)
      : options_(options),
        bounds_(bounds),
        start_(start),
        goal_(goal),
        volume_(bounds.size_m().prod()),
        gamma_(options.gamma_m > 0.0 ? options.gamma_m : detail::rrtStarGamma(volume_)),
        c_min_((goal - start).norm()) {}

  // Volume of the informed set, once a path exists (else the bounds').
  [[nodiscard]] double informedVolume() const {
    if (!options_.informed || goal_node < 0) return volume_;
    return std::min(volume_, detail::informedSetVolume(tree.costOf(goal_node), c_min_));
  }

  [[nodiscard]] double radius() const {
    if (options_.rewire_radius_m > 0.0) return options_.rewire_radius_m;
    const double n = static_cast<double>(tree.position.size() + 1);
    // With informed sampling the measure of the informed set replaces the bounds' (Gammell et
    // al. 2018), so the neighbourhoods keep shrinking as the samples concentrate.
    const double g = options_.gamma_m > 0.0 || informedVolume() >= volume_
                         ? gamma_
                         : gamma_ * std::cbrt(informedVolume() / volume_);
    const double r = g * std::cbrt(std::log(n) / n);
    return options_.use_epsilon ? std::min(r, options_.epsilon_m) : r;
  }

  // The goal with probability goal_bias; else uniform in the bounds, or, with informed sampling
  // once a path exists, in the informed set (counted in stats.samples, rejections included).
  Vec3 sample(SplitMix64& rng, PlannerStats& stats) const {
    Vec3 q;
    if (rng.uniform01() < options_.goal_bias) {
      q = goal_;
      ++stats.samples;
    } else if (options_.informed && found) {
      const double c_best = tree.costOf(goal_node);
      // Sample the smaller of the two sets, reject outside the other.
      const bool in_ellipsoid = informedVolume() < volume_;
      for (int attempt = 0;; ++attempt) {
        ++stats.samples;
        if (in_ellipsoid) {
          q = sampleProlateHyperspheroid(start_, goal_, c_best, rng);
          if (bounds_.contains(q)) break;
        } else {
          q = uniformIn(bounds_, rng);
          if ((q - start_).norm() + (q - goal_).norm() <= c_best) break;
        }
        if (attempt == 10000) {  // numerically empty intersection: fall back to the bounds
          q = uniformIn(bounds_, rng);
          break;
        }
      }
    } else {
      q = uniformIn(bounds_, rng);
      ++stats.samples;
    }
    return q;
  }

  // The best path is certified whenever it improves, so that the answer at the deadline is a
  // certified path without any work after it (certification is polled like the search).
  void certifyBest(const CollisionChecker& checker, TerminationPoll& poll,
                   std::chrono::steady_clock::time_point t0, PlannerStats& stats) {
    if (!options_.certify || goal_node < 0 || !(tree.costOf(goal_node) < certified_cost_)) {
      return;
    }
    const auto tc = std::chrono::steady_clock::now();
    certified_cost_ = tree.costOf(goal_node);  // tried once per improvement
    std::vector<Vec3> path = tree.pathTo(goal_node);
    if (certifyPathRepairing(checker, path, poll)) {
      certified = std::move(path);
      const double t_s = detail::secondsSince(t0);
      stats.cost_over_time.push_back({t_s, pathCost_m(certified)});
      if (options_.on_improved) options_.on_improved(t_s, certified);
    } else if (!poll.fired()) {
      uncertified_ = true;
    }
    certify_s_ += detail::secondsSince(tc);
  }

  // Puts the path found in `result`: without certify the tree's, else the last certified one
  // (none: kUncertified when an improved path failed its certification, else kTimeout). The
  // certifications' time moves from find_s to shorten_s.
  void recordBest(PlanResult& result) {
    std::vector<Vec3> path;
    if (!options_.certify) {
      path = tree.pathTo(goal_node);
    } else if (!certified.empty()) {
      path = std::move(certified);
    } else {
      result.status = uncertified_ ? PlannerStatus::kUncertified : PlannerStatus::kTimeout;
    }
    result.stats.find_s -= certify_s_;
    result.stats.shorten_s = certify_s_;
    result.stats.waypoints = path.size();
    result.stats.cost_m = pathCost_m(path);
    result.path = std::move(path);
  }

  detail::StarTree tree;
  std::int32_t goal_node = -1;
  bool found = false;
  std::vector<Vec3> certified;  // the best certified path

 private:
  const RrtStarOptions& options_;
  Bounds bounds_;
  Vec3 start_;
  Vec3 goal_;
  double volume_;
  double gamma_;
  double c_min_;
  double certified_cost_ = std::numeric_limits<double>::infinity();
  bool uncertified_ = false;  // an improved path failed its certification
  double certify_s_ = 0.0;
};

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

Vec3 sampleProlateHyperspheroid(const Vec3& a, const Vec3& b, double diameter_m, SplitMix64& rng) {
  const double c_min = (b - a).norm();
  const double c = std::max(diameter_m, c_min);
  // Uniform in the unit ball by rejection from the cube, drawn z, y, x in statements of their
  // own (a constructor's argument order is unspecified: every compiler draws the same points).
  Vec3 ball;
  do {
    const double z = rng.uniform(-1.0, 1.0);
    const double y = rng.uniform(-1.0, 1.0);
    ball = Vec3(rng.uniform(-1.0, 1.0), y, z);
  } while (ball.squaredNorm() > 1.0);
  const double conjugate = std::sqrt(std::max(0.0, c * c - c_min * c_min)) / 2.0;
  const Vec3 scaled(ball.x() * c / 2.0, ball.y() * conjugate, ball.z() * conjugate);
  const Eigen::Matrix3d rotation =
      c_min > 0.0
          ? Eigen::Quaterniond::FromTwoVectors(Vec3::UnitX(), (b - a) / c_min).toRotationMatrix()
          : Eigen::Matrix3d::Identity();
  return (a + b) / 2.0 + rotation * scaled;
}

RrtStar::RrtStar(RrtStarOptions options, std::string name)
    : options_(options), name_(std::move(name)), rng_(options.seed) {
  options_.validate();
}

PlanResult RrtStar::solve(const CollisionChecker& checker, const Vec3& start, const Vec3& goal,
                          const TerminationCondition& termination) {
  detail::SolveRun run = detail::beginSolve(checker, start, goal, rng_, options_.seed);
  if (!run.endpointsValid()) return run.finish();
  PlanResult& result = run.result;
  const detail::CountingChecker& counted = run.counted;

  const auto t0 = std::chrono::steady_clock::now();
  StarSearch search(options_, counted.bounds(), start, goal);
  detail::StarTree& tree = search.tree;
  tree.add(start, -1);
  TerminationPoll poll(termination, &result.stats.iterations);
  const double eps = options_.epsilon_m;
  // Adds x under its cheapest free neighbour and rewires the neighbours through it.
  auto insert = [&](const Vec3& x, std::int32_t near) -> std::int32_t {
    return detail::insertWithRewiring(tree, x, near, search.radius(), counted, poll, goal,
                                      std::numeric_limits<double>::infinity());
  };
  while (!poll.stopNow()) {
    ++result.stats.iterations;
    const Vec3 q = search.sample(rng_, result.stats);
    const auto near = static_cast<std::int32_t>(tree.index.nearest(q));
    const Vec3 from = tree.at(near);
    const double d = (q - from).norm();
    if (d <= 0.0) continue;
    const Vec3 x = options_.use_epsilon && d > eps ? Vec3(from + (q - from) * (eps / d)) : q;
    if (!counted.isSegmentFree(from, x)) continue;
    const std::int32_t added = insert(x, near);
    search.certifyBest(checker, poll, t0, result.stats);
    if (added < 0 || search.goal_node >= 0) continue;
    if (x == goal) {
      search.goal_node = added;
    } else {
      const double reach = options_.use_epsilon ? eps : search.radius();
      if ((goal - x).norm() <= reach && counted.isSegmentFree(x, goal)) {
        search.goal_node = insert(goal, added);
      }
    }
    if (search.goal_node >= 0) {
      search.found = true;
      const auto first = tree.pathTo(search.goal_node);
      result.stats.cost_found_m = pathCost_m(first);
      result.stats.waypoints_found = first.size();
      search.certifyBest(checker, poll, t0, result.stats);
      if (options_.stop_at_first_path && (!options_.certify || !search.certified.empty())) break;
    }
  }
  result.stats.find_s = detail::secondsSince(t0);
  result.stats.nodes_a_found = tree.position.size();
  result.stats.nodes_a = tree.position.size();
  if (!search.found) {
    result.status = PlannerStatus::kTimeout;
    return run.finish();
  }
  search.recordBest(result);
  return run.finish();
}

}  // namespace rope::planner
