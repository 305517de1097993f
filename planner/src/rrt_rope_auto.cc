#include "rope/planner/rrt_rope_auto.h"

#include "solve_steps.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <utility>
#include <stdexcept>
#include <string>

namespace rope::planner {

void RrtRopeAutoOptions::validate() const {
  const auto bad = [](const std::string& field, const std::string& problem) {
    throw std::invalid_argument("RrtRopeAutoOptions: " + field + ": " + problem);
  };
  if (candidates_m.empty() || candidates_m.size() > 32) {
    bad("candidates_m", "needs 1 to 32 deltas (got " + std::to_string(candidates_m.size()) + ")");
  }
  for (std::size_t i = 0; i < candidates_m.size(); ++i) {
    const double d = candidates_m[i];
    for (std::size_t j = 0; j < i; ++j) {
      if (candidates_m[j] == d) bad("candidates_m", "repeats " + std::to_string(d));
    }
    RrtRopeOptions o = rope;
    o.delta_m = d;
    o.epsilon_m = d;
    o.validate();  // names delta_m for a bad candidate
  }
  if (!(std::isfinite(speed_mps) && speed_mps > 0.0)) {
    bad("speed_mps", "must be finite and > 0 (got " + std::to_string(speed_mps) + ")");
  }
  model.validate();
}

void DeltaModel::validate() const {
  const auto bad = [](std::size_t i, const std::string& field, double v, const char* problem) {
    throw std::invalid_argument("DeltaModel: points[" + std::to_string(i) + "]." + field + ": " +
                                problem + " (got " + std::to_string(v) + ")");
  };
  std::map<std::pair<double, double>, std::size_t> seen;  // (distance, speed) -> point
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Point& p = points[i];
    if (!(std::isfinite(p.distance_m) && p.distance_m > 0.0)) {
      bad(i, "distance_m", p.distance_m, "must be finite and > 0");
    }
    if (!(std::isfinite(p.speed_mps) && p.speed_mps > 0.0)) {
      bad(i, "speed_mps", p.speed_mps, "must be finite and > 0");
    }
    if (!(std::isfinite(p.delta_m) && p.delta_m >= 1e-4 && p.delta_m <= 100.0)) {
      bad(i, "delta_m", p.delta_m, "must be in [1e-4, 100] m");
    }
    if (!seen.emplace(std::pair{p.distance_m, p.speed_mps}, i).second) {
      bad(i, "speed_mps", p.speed_mps, "repeats a (distance, speed) of an earlier point");
    }
  }
}

namespace {
// y at x on the polyline through (xs, ys) (xs ascending), held beyond its ends.
double interpolate(const std::vector<std::pair<double, double>>& xy, double x) {
  if (x <= xy.front().first) return xy.front().second;
  if (x >= xy.back().first) return xy.back().second;
  for (std::size_t k = 1; k < xy.size(); ++k) {
    if (x <= xy[k].first) {
      const auto& [x0, y0] = xy[k - 1];
      const auto& [x1, y1] = xy[k];
      return y0 + (y1 - y0) * (x - x0) / (x1 - x0);
    }
  }
  return xy.back().second;
}
}  // namespace

double DeltaModel::deltaFor(double distance_m, double speed_mps) const {
  std::map<double, std::vector<std::pair<double, double>>> by_distance;  // log v -> delta*
  for (const Point& p : points) {
    by_distance[p.distance_m].emplace_back(std::log(p.speed_mps), p.delta_m);
  }
  std::vector<std::pair<double, double>> at_distance;  // distance -> delta* at this speed
  const double lv = std::log(speed_mps);
  for (auto& [d, curve] : by_distance) {
    std::sort(curve.begin(), curve.end());
    at_distance.emplace_back(d, interpolate(curve, lv));
  }
  return interpolate(at_distance, distance_m);
}

RrtRopeAuto::RrtRopeAuto(RrtRopeAutoOptions options, std::string name)
    : options_(std::move(options)), name_(std::move(name)) {
  options_.validate();
}

PlanResult RrtRopeAuto::solve(const CollisionChecker& checker, const Vec3& start, const Vec3& goal,
                              const TerminationCondition& termination) {
  const auto t0 = std::chrono::steady_clock::now();
  selection_ = DeltaSelection{};
  selection_.speed_mps = options_.speed_mps;
  chosen_.reset();
  PlanResult best;
  PlannerStats total;  // the work of every candidate
  PlannerStatus last_status = PlannerStatus::kTimeout;
  double best_score = std::numeric_limits<double>::infinity();
  // One iteration count over all candidates, so that an iteration limit bounds the whole query.
  std::uint64_t offset = 0;
  const TerminationCondition shared = TerminationCondition::fromFunction(
      [&termination, &offset](std::uint64_t it) { return termination.shouldStop(offset + it); });

  selection_.by_model = !options_.model.empty();
  const std::vector<double> candidates =
      selection_.by_model
          ? std::vector<double>{options_.model.deltaFor((goal - start).norm(), options_.speed_mps)}
          : options_.candidates_m;
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    DeltaCandidate c;
    c.delta_m = candidates[i];
    if (i > 0 && termination.shouldStop(offset)) {
      selection_.candidates.push_back(c);  // not run
      continue;
    }
    RrtRopeOptions o = options_.rope;
    o.delta_m = c.delta_m;
    o.epsilon_m = c.delta_m;
    auto rope = std::make_unique<RrtRope>(o);
    const auto tc = std::chrono::steady_clock::now();
    PlanResult r = rope->solve(checker, start, goal, shared);
    c.time_s = detail::secondsSince(tc);
    c.ran = true;
    c.status = r.status;
    offset += r.stats.iterations;
    total.iterations += r.stats.iterations;
    total.samples += r.stats.samples;
    total.point_checks += r.stats.point_checks;
    total.segment_checks += r.stats.segment_checks;
    total.shorten_segment_checks += r.stats.shorten_segment_checks;
    total.find_s += r.stats.find_s;
    total.shorten_s += r.stats.shorten_s;
    last_status = r.status;
    if (r.status == PlannerStatus::kExact) {
      c.cost_m = r.stats.cost_m;
      c.g_s = c.cost_m / options_.speed_mps + c.time_s;
      const double score = options_.score == DeltaScore::kShortest ? c.cost_m : c.g_s;
      if (score < best_score - kTie_m) {
        best_score = score;
        best = std::move(r);
        chosen_ = std::move(rope);
        selection_.chosen = static_cast<int>(i);
        total.cost_over_time.push_back({detail::secondsSince(t0), c.cost_m});
      }
    }
    selection_.candidates.push_back(c);
    // The endpoints are the same for every delta: an invalid one ends the query.
    if (r.status == PlannerStatus::kInvalidStart || r.status == PlannerStatus::kInvalidGoal) {
      best.stats = r.stats;
      break;
    }
  }

  PlanResult result;
  if (selection_.chosen >= 0) {
    result = std::move(best);
    selection_.chosen_delta_m = candidates[static_cast<std::size_t>(selection_.chosen)];
  } else {
    result.status = last_status;
    result.stats = best.stats;
  }
  result.stats.iterations = total.iterations;
  result.stats.samples = total.samples;
  result.stats.point_checks = total.point_checks;
  result.stats.segment_checks = total.segment_checks;
  result.stats.shorten_segment_checks = total.shorten_segment_checks;
  result.stats.find_s = total.find_s;
  result.stats.shorten_s = total.shorten_s;
  result.stats.cost_over_time = std::move(total.cost_over_time);
  selection_.total_s = detail::secondsSince(t0);
  if (selection_.chosen >= 0) {
    selection_.g_s = result.stats.cost_m / options_.speed_mps + selection_.total_s;
  }
  return result;
}

}  // namespace rope::planner
