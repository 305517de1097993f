// Rope shortening (rope_shortener.h): the options and the entry points. The shortener itself is
// detail::Shortener (shortener.h), its passes in the shortener_*.cc files.

#include "rope/planner/rope_shortener.h"

#include "shortener.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace rope::planner {

void ShortenOptions::validate() const {
  if (!std::isfinite(delta_m) || delta_m <= 0.0) {
    throw std::invalid_argument("ShortenOptions: delta_m: must be positive and finite (got " +
                                std::to_string(delta_m) + ")");
  }
  if (max_passes == 0) throw std::invalid_argument("ShortenOptions: max_passes: must be >= 1");
  if (refine_rounds_per_pass == 0) {
    throw std::invalid_argument("ShortenOptions: refine_rounds_per_pass: must be >= 1");
  }
  if (!(refine_convergence_ratio >= 0.0 && refine_convergence_ratio < 1.0)) {
    throw std::invalid_argument(
        "ShortenOptions: refine_convergence_ratio: must be in [0, 1) (got " +
        std::to_string(refine_convergence_ratio) + ")");
  }
  if (!(convergence_ratio >= 0.0 && convergence_ratio < 1.0)) {
    throw std::invalid_argument("ShortenOptions: convergence_ratio: must be in [0, 1) (got " +
                                std::to_string(convergence_ratio) + ")");
  }
  if (!std::isfinite(shift_wraps_m) || shift_wraps_m < 0.0) {
    throw std::invalid_argument("ShortenOptions: shift_wraps_m: must be >= 0 and finite (got " +
                                std::to_string(shift_wraps_m) + ")");
  }
  if (!std::isfinite(wrap_gap_m) || wrap_gap_m <= 0.0) {
    throw std::invalid_argument("ShortenOptions: wrap_gap_m: must be positive and finite (got " +
                                std::to_string(wrap_gap_m) + ")");
  }
  if (witnesses > 1024) {
    throw std::invalid_argument("ShortenOptions: witnesses: must be in [0, 1024] (got " +
                                std::to_string(witnesses) + ")");
  }
  if (taut_max_rounds == 0)
    throw std::invalid_argument("ShortenOptions: taut_max_rounds: must be >= 1");
  if (taut_halvings < 1) {
    throw std::invalid_argument("ShortenOptions: taut_halvings: must be >= 1 (got " +
                                std::to_string(taut_halvings) + ")");
  }
  if (!(taut_convergence_ratio >= 0.0 && taut_convergence_ratio < 1.0)) {
    throw std::invalid_argument("ShortenOptions: taut_convergence_ratio: must be in [0, 1) (got " +
                                std::to_string(taut_convergence_ratio) + ")");
  }
  if (!std::isfinite(taut_min_move_gain_m) || taut_min_move_gain_m < 0.0) {
    throw std::invalid_argument(
        "ShortenOptions: taut_min_move_gain_m: must be >= 0 and finite (got " +
        std::to_string(taut_min_move_gain_m) + ")");
  }
  if (!std::isfinite(taut_clearance_m) || taut_clearance_m <= 0.0) {
    throw std::invalid_argument(
        "ShortenOptions: taut_clearance_m: must be positive and finite (got " +
        std::to_string(taut_clearance_m) + ")");
  }
  if (max_new_nodes == 0 || max_new_nodes > kMaxNewNodes) {
    throw std::invalid_argument("ShortenOptions: max_new_nodes: must be in [1, " +
                                std::to_string(kMaxNewNodes) + "] (got " +
                                std::to_string(max_new_nodes) + ")");
  }
  if (!std::isfinite(min_gain_m) || min_gain_m < 0.0) {
    throw std::invalid_argument("ShortenOptions: min_gain_m: must be >= 0 and finite (got " +
                                std::to_string(min_gain_m) + ")");
  }
  if (!(min_gain_ratio >= 0.0 && min_gain_ratio < 1.0)) {
    throw std::invalid_argument("ShortenOptions: min_gain_ratio: must be in [0, 1) (got " +
                                std::to_string(min_gain_ratio) + ")");
  }
}

ShortenOptions ShortenOptions::paperExact(double delta_m) {
  ShortenOptions o;
  o.delta_m = delta_m;
  o.converge = false;
  o.max_passes = 1;
  o.min_gain_m = 0.0;
  o.min_gain_ratio = 0.0;
  o.defer_piece_certification = false;
  o.refine_corners = false;
  o.slide_corners = false;
  o.shift_wraps_m = 0.0;
  o.shift_when_converged = false;
  o.taut_corners = false;
  o.restart_after_shortcut = true;
  return o;
}

namespace {

std::vector<Vec3> shortenWith(const CollisionChecker& checker, Forest* forest,
                              const std::vector<Vec3>* path, const ShortenOptions& options,
                              const TerminationCondition& termination, ShortenStats* stats) {
  options.validate();
  ShortenStats local;
  ShortenStats& s = stats != nullptr ? *stats : local;
  TerminationPoll poll(termination);
  detail::Budget budget{poll, options.max_new_nodes};
  detail::Shortener shortener(checker, forest, options, s, budget);
  if (forest != nullptr) {
    shortener.initFromForest();
  } else {
    shortener.initFromPath(*path);
  }
  std::vector<Vec3> out = shortener.run();
  s.stopped = poll.fired();
  s.node_limit_reached = budget.node_limit_reached;
  return out;
}

}  // namespace

std::vector<Vec3> shortenTrees(const CollisionChecker& checker, Forest& forest,
                               const ShortenOptions& options, ShortenStats* stats) {
  return shortenWith(checker, &forest, nullptr, options, TerminationCondition::never(), stats);
}

std::vector<Vec3> shortenTrees(const CollisionChecker& checker, Forest& forest,
                               const ShortenOptions& options,
                               const TerminationCondition& termination, ShortenStats* stats) {
  return shortenWith(checker, &forest, nullptr, options, termination, stats);
}

std::vector<Vec3> shortenPath(const CollisionChecker& checker, const std::vector<Vec3>& path,
                              const ShortenOptions& options, ShortenStats* stats) {
  return shortenPath(checker, path, options, TerminationCondition::never(), stats);
}

std::vector<Vec3> shortenPath(const CollisionChecker& checker, const std::vector<Vec3>& path,
                              const ShortenOptions& options,
                              const TerminationCondition& termination, ShortenStats* stats) {
  options.validate();
  if (path.size() < 3) return path;
  return shortenWith(checker, nullptr, &path, options, termination, stats);
}

}  // namespace rope::planner
