#include "rope/planner/rrt_rope_auto.h"

#include "solve_steps.h"

#include <chrono>
#include <cmath>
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
}

RrtRopeAuto::RrtRopeAuto(RrtRopeAutoOptions options, std::string name)
    : options_(std::move(options)), name_(std::move(name)) {
  options_.validate();
}

PlanResult RrtRopeAuto::solve(const CollisionChecker& checker, const Vec3& start,
                              const Vec3& goal, const TerminationCondition& termination) {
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

  for (std::size_t i = 0; i < options_.candidates_m.size(); ++i) {
    DeltaCandidate c;
    c.delta_m = options_.candidates_m[i];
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
    selection_.chosen_delta_m = options_.candidates_m[static_cast<std::size_t>(selection_.chosen)];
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
